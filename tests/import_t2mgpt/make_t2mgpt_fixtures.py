# Writes T2M-GPT-format checkpoints for the import-t2mgpt tests, with Debian's python3-torch
# (/usr/bin/python3, torch 1.13): modules with T2M-GPT's structure and state-dict names
# (REFERENCE.md), saved as T2M-GPT saves them ({'net': state_dict} / {'trans': state_dict},
# zip format, OrderedDict), plus every tensor in an .npz and reference outputs of small forward
# passes, so the C++ side can compare values exactly and outputs within 1e-5.
#
# usage: /usr/bin/python3 make_t2mgpt_fixtures.py OUT_DIR [--converter]
# --converter writes only what the converter's tests need: the small VQ-VAE and GPT, Mean/Std,
# and clip_text.pt, a TorchScript CLIP text tower with OpenAI CLIP's names and shapes
# (nn.MultiheadAttention's fused in_proj_weight, text_projection [width, embed]) and random
# weights, at width 64 so the test stays small.
import collections
import math
import os
import sys

import numpy as np
import torch
import torch.nn as nn

OUT = sys.argv[1]
CONVERTER_ONLY = len(sys.argv) > 2 and sys.argv[2] == '--converter'
torch.manual_seed(1234)
torch.set_num_threads(1)


def path(name):
    return os.path.join(OUT, name)


# ---- VQ-VAE (T2M-GPT's HumanVQVAE -> VQVAE_251 -> Encoder / QuantizeEMAReset / Decoder) ----
class ResConv1DBlock(nn.Module):
    def __init__(self, width, dilation):
        super().__init__()
        self.norm1 = nn.Identity()
        self.norm2 = nn.Identity()
        self.activation1 = nn.ReLU()
        self.activation2 = nn.ReLU()
        self.conv1 = nn.Conv1d(width, width, 3, 1, dilation, dilation)
        self.conv2 = nn.Conv1d(width, width, 1, 1, 0)

    def forward(self, x):
        return x + self.conv2(self.activation2(self.conv1(self.activation1(self.norm1(x)))))


class Resnet1D(nn.Module):
    def __init__(self, width, depth, growth):
        super().__init__()
        blocks = [ResConv1DBlock(width, growth ** d) for d in range(depth)]
        self.model = nn.Sequential(*blocks[::-1])  # dilations 9, 3, 1

    def forward(self, x):
        return self.model(x)


class Encoder(nn.Module):
    def __init__(self, dim, width, code_dim, down_t, depth, growth):
        super().__init__()
        layers = [nn.Conv1d(dim, width, 3, 1, 1), nn.ReLU()]
        for _ in range(down_t):
            layers.append(nn.Sequential(nn.Conv1d(width, width, 4, 2, 1),
                                        Resnet1D(width, depth, growth)))
        layers.append(nn.Conv1d(width, code_dim, 3, 1, 1))
        self.model = nn.Sequential(*layers)


class Decoder(nn.Module):
    def __init__(self, dim, width, code_dim, down_t, depth, growth):
        super().__init__()
        layers = [nn.Conv1d(code_dim, width, 3, 1, 1), nn.ReLU()]
        for _ in range(down_t):
            layers.append(nn.Sequential(Resnet1D(width, depth, growth),
                                        nn.Upsample(scale_factor=2, mode='nearest'),
                                        nn.Conv1d(width, width, 3, 1, 1)))
        layers += [nn.Conv1d(width, width, 3, 1, 1), nn.ReLU(), nn.Conv1d(width, dim, 3, 1, 1)]
        self.model = nn.Sequential(*layers)

    def forward(self, x):
        return self.model(x)


class QuantizeEMAReset(nn.Module):
    def __init__(self, nb_code, code_dim):
        super().__init__()
        self.register_buffer('codebook', torch.randn(nb_code, code_dim))


class VQVAE_251(nn.Module):
    def __init__(self, dim, width, code_dim, nb_code, down_t=2, depth=3, growth=3):
        super().__init__()
        self.encoder = Encoder(dim, width, code_dim, down_t, depth, growth)
        self.quantizer = QuantizeEMAReset(nb_code, code_dim)
        self.decoder = Decoder(dim, width, code_dim, down_t, depth, growth)

    def decode_codes(self, codes):  # (B, T') -> (B, T, dim)
        x = self.quantizer.codebook[codes].permute(0, 2, 1)
        return self.decoder(x).permute(0, 2, 1)


class HumanVQVAE(nn.Module):
    def __init__(self, **kw):
        super().__init__()
        self.vqvae = VQVAE_251(**kw)


# ---- GPT (T2M-GPT's Text2Motion_Transformer: CrossCondTransBase + CrossCondTransHead) ----
class CausalCrossConditionalSelfAttention(nn.Module):
    def __init__(self, embed, block_size, heads):
        super().__init__()
        self.key = nn.Linear(embed, embed)
        self.query = nn.Linear(embed, embed)
        self.value = nn.Linear(embed, embed)
        self.attn_drop = nn.Dropout(0.1)
        self.resid_drop = nn.Dropout(0.1)
        self.proj = nn.Linear(embed, embed)
        self.register_buffer('mask', torch.tril(torch.ones(block_size, block_size))
                             .view(1, 1, block_size, block_size))
        self.n_head = heads

    def forward(self, x):
        B, T, C = x.size()
        h = self.n_head
        k = self.key(x).view(B, T, h, C // h).transpose(1, 2)
        q = self.query(x).view(B, T, h, C // h).transpose(1, 2)
        v = self.value(x).view(B, T, h, C // h).transpose(1, 2)
        att = (q @ k.transpose(-2, -1)) * (1.0 / math.sqrt(k.size(-1)))
        att = att.masked_fill(self.mask[:, :, :T, :T] == 0, float('-inf'))
        att = self.attn_drop(torch.softmax(att, dim=-1))
        y = (att @ v).transpose(1, 2).contiguous().view(B, T, C)
        return self.resid_drop(self.proj(y))


class Block(nn.Module):
    def __init__(self, embed, block_size, heads, fc_rate):
        super().__init__()
        self.ln1 = nn.LayerNorm(embed)
        self.ln2 = nn.LayerNorm(embed)
        self.attn = CausalCrossConditionalSelfAttention(embed, block_size, heads)
        self.mlp = nn.Sequential(nn.Linear(embed, fc_rate * embed), nn.GELU(),
                                 nn.Linear(fc_rate * embed, embed), nn.Dropout(0.1))

    def forward(self, x):
        x = x + self.attn(self.ln1(x))
        return x + self.mlp(self.ln2(x))


class PositionEmbedding(nn.Module):
    def __init__(self, block_size, embed):
        super().__init__()
        pe = torch.zeros(block_size, embed)
        position = torch.arange(0, block_size).unsqueeze(1).float()
        div = torch.exp(torch.arange(0, embed, 2).float() * -(math.log(10000.0) / embed))
        pe[:, 0::2] = torch.sin(position * div)
        pe[:, 1::2] = torch.cos(position * div)
        self.embed = nn.Parameter(pe.unsqueeze(1), requires_grad=False)

    def forward(self, x):  # (B, L, E)
        return x + self.embed[:x.shape[1]].permute(1, 0, 2)


class CrossCondTransBase(nn.Module):
    def __init__(self, num_vq, embed, clip_dim, block_size, layers, heads, fc_rate):
        super().__init__()
        self.tok_emb = nn.Embedding(num_vq + 2, embed)
        self.cond_emb = nn.Linear(clip_dim, embed)
        self.pos_embedding = nn.Embedding(block_size, embed)
        self.drop = nn.Dropout(0.1)
        self.blocks = nn.Sequential(*[Block(embed, block_size, heads, fc_rate)
                                      for _ in range(layers)])
        self.pos_embed = PositionEmbedding(block_size, embed)

    def forward(self, idx, clip_feature):
        x = torch.cat([self.cond_emb(clip_feature).unsqueeze(1), self.tok_emb(idx)], dim=1)
        return self.blocks(self.pos_embed(x))


class CrossCondTransHead(nn.Module):
    def __init__(self, num_vq, embed, block_size, layers, heads, fc_rate):
        super().__init__()
        self.blocks = nn.Sequential(*[Block(embed, block_size, heads, fc_rate)
                                      for _ in range(layers)])
        self.ln_f = nn.LayerNorm(embed)
        self.head = nn.Linear(embed, num_vq + 1, bias=False)

    def forward(self, x):
        return self.head(self.ln_f(self.blocks(x)))


class Text2Motion_Transformer(nn.Module):
    def __init__(self, num_vq, embed, clip_dim, block_size, layers, heads, fc_rate=4):
        super().__init__()
        self.trans_base = CrossCondTransBase(num_vq, embed, clip_dim, block_size, layers, heads,
                                             fc_rate)
        self.trans_head = CrossCondTransHead(num_vq, embed, block_size, layers, heads, fc_rate)

    def forward(self, idx, clip_feature):
        return self.trans_head(self.trans_base(idx, clip_feature))


def save_npz(name, state):
    np.savez(path(name), **{k: v.detach().float().numpy() for k, v in state.items()})


def save_vq(prefix, net, codes):
    net.eval()
    state = net.state_dict()
    assert isinstance(state, collections.OrderedDict)
    torch.save({'net': state}, path(prefix + '.pth'))
    save_npz(prefix + '.npz', state)
    with torch.no_grad():
        decoded = net.vqvae.decode_codes(codes)
    np.save(path(prefix + '_codes.npy'), codes.numpy().astype(np.int64))
    np.save(path(prefix + '_decoded.npy'), decoded.numpy().astype(np.float32))
    return state


if not CONVERTER_ONLY:
    # Full size: T2M-GPT's released VQ-VAE (263 in, width 512, 512 x 512 codebook).
    save_vq('vq_full', HumanVQVAE(dim=263, width=512, code_dim=512, nb_code=512),
            torch.randint(0, 512, (1, 4)))

# Reduced widths (same key names) for the error and variant tests.
small = HumanVQVAE(dim=263, width=32, code_dim=16, nb_code=64)
state = save_vq('vq_small', small, torch.randint(0, 64, (2, 3)))


def write_variants():
    missing = collections.OrderedDict(state)
    del missing['vqvae.decoder.model.2.0.model.1.conv1.bias']
    torch.save({'net': missing}, path('vq_small_missing.pth'))

    misshaped = collections.OrderedDict(state)
    misshaped['vqvae.decoder.model.4.weight'] = torch.randn(32, 32, 2)
    torch.save({'net': misshaped}, path('vq_small_misshaped.pth'))

    extra = collections.OrderedDict(state)
    extra['vqvae.quantizer.code_usage'] = torch.zeros(64)
    torch.save({'net': extra}, path('vq_small_extra.pth'))

    torch.save({'net': state}, path('vq_small_legacy.pth'), _use_new_zipfile_serialization=False)

    half = collections.OrderedDict((k, v.half()) for k, v in state.items())
    torch.save({'net': half}, path('vq_small_half.pth'))
    save_npz('vq_small_half.npz', half)

    # A strided view with a storage offset: the codebook as a transposed slice of a larger tensor.
    view = collections.OrderedDict(state)
    big = torch.randn(20, 64)
    view['vqvae.quantizer.codebook'] = big[2:18].t()
    assert not view['vqvae.quantizer.codebook'].is_contiguous()
    torch.save({'net': view}, path('vq_small_view.pth'))
    save_npz('vq_small_view.npz', view)


if not CONVERTER_ONLY:
    write_variants()

# GPT at reduced width (embed 64, 4 heads, 2 + 2 layers), T2M-GPT's block size and CLIP size.
gpt = Text2Motion_Transformer(num_vq=64, embed=64, clip_dim=512, block_size=51, layers=2,
                              heads=4)
with torch.no_grad():
    for name, p in gpt.named_parameters():
        if name.endswith('pos_embed.embed'):
            continue
        p.add_(0.05 * torch.randn_like(p))  # LayerNorm weights and biases away from 1 and 0
gpt.eval()
gpt_state = gpt.state_dict()
torch.save({'trans': gpt_state}, path('gpt_small.pth'))
torch.save({'trans': dict(gpt_state)}, path('gpt_small_plain_dict.pth'))
save_npz('gpt_small.npz', gpt_state)
clip = torch.randn(1, 512)
tokens = torch.tensor([[3, 17, 63, 0, 42]])
with torch.no_grad():
    logits = gpt(tokens, clip)
np.save(path('gpt_small_clip.npy'), clip.numpy())
np.save(path('gpt_small_tokens.npy'), tokens.numpy().astype(np.int64))
np.save(path('gpt_small_logits.npy'), logits.numpy())

np.save(path('Mean.npy'), np.random.RandomState(0).randn(263).astype(np.float32))
np.save(path('Std.npy'), (0.5 + np.random.RandomState(1).rand(263)).astype(np.float32))


# ---- CLIP's text tower with OpenAI CLIP's module names (clip/model.py), random weights ----
class QuickGELU(nn.Module):
    def forward(self, x):
        return x * torch.sigmoid(1.702 * x)


class ResidualAttentionBlock(nn.Module):
    def __init__(self, width, heads, mask):
        super().__init__()
        self.attn = nn.MultiheadAttention(width, heads)
        self.ln_1 = nn.LayerNorm(width)
        self.mlp = nn.Sequential(collections.OrderedDict([
            ('c_fc', nn.Linear(width, 4 * width)), ('gelu', QuickGELU()),
            ('c_proj', nn.Linear(4 * width, width))]))
        self.ln_2 = nn.LayerNorm(width)
        self.register_buffer('mask', mask, persistent=False)

    def forward(self, x):  # (L, B, W)
        h = self.ln_1(x)
        x = x + self.attn(h, h, h, need_weights=False, attn_mask=self.mask)[0]
        return x + self.mlp(self.ln_2(x))


class Transformer(nn.Module):
    def __init__(self, width, layers, heads, mask):
        super().__init__()
        self.resblocks = nn.Sequential(*[ResidualAttentionBlock(width, heads, mask)
                                         for _ in range(layers)])

    def forward(self, x):
        return self.resblocks(x)


class ClipText(nn.Module):
    def __init__(self, vocab=49408, context=77, width=64, layers=1, heads=1, embed=512):
        super().__init__()
        mask = torch.full((context, context), float('-inf')).triu(1)
        self.token_embedding = nn.Embedding(vocab, width)
        self.positional_embedding = nn.Parameter(0.01 * torch.randn(context, width))
        self.transformer = Transformer(width, layers, heads, mask)
        self.ln_final = nn.LayerNorm(width)
        self.text_projection = nn.Parameter(width ** -0.5 * torch.randn(width, embed))

    def forward(self, ids):
        x = self.token_embedding(ids) + self.positional_embedding
        x = self.transformer(x.permute(1, 0, 2)).permute(1, 0, 2)
        x = self.ln_final(x)
        return x[torch.arange(x.shape[0]), ids.argmax(-1)] @ self.text_projection


clip_text = ClipText().eval()
ids = torch.zeros(1, 77, dtype=torch.long)
ids[0, :4] = torch.tensor([49406, 320, 2533, 49407])  # <|startoftext|> a person <|endoftext|>
with torch.no_grad():
    traced = torch.jit.trace(clip_text, ids)
traced.save(path('clip_text.pt'))
np.save(path('clip_text_ids.npy'), ids.numpy().astype(np.int64))
np.save(path('clip_text_feature.npy'), traced(ids).detach().numpy())
print('ok')
