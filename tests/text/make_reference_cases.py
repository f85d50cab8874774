#!/usr/bin/env python3
"""Makes data/reference_cases.jsonl: more texts with the ids CLIP's tokenizer gives them
(texts chosen so that ftfy.fix_text, left out below, would not change them).

The ids come from CLIP's simple_tokenizer algorithm written out here in Python with the same
libraries CLIP uses (the `regex` module, html, unicodedata), less ftfy.fix_text, whose share of
the work the C++ tokenizer takes as documented in runtime/text/README.md: html.unescape twice,
then NFC. Before writing anything the script checks that it reproduces every line of
data/clip_tokenizer_cases.jsonl (ids from CLIP's own tokenizer), so it is a faithful reference.

    python3 tests/text/make_reference_cases.py   # needs `regex` (pip or python3-regex)

A case with "utf8_hex" gives raw bytes (maybe ill-formed) instead of "text"; they are read as
Python's bytes.decode('utf-8', 'replace') does.
"""
import gzip
import html
import json
import os
import unicodedata

import regex

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
MERGES = os.path.join(ROOT, "assets", "clip", "bpe_simple_vocab_16e6.txt.gz")
PATTERN = regex.compile(
    r"""<\|startoftext\|>|<\|endoftext\|>|'s|'t|'re|'ve|'m|'ll|'d|[\p{L}]+|[\p{N}]|[^\s\p{L}\p{N}]+""",
    regex.IGNORECASE)


def byte_alphabet():
    printable = (list(range(ord("!"), ord("~") + 1)) + list(range(ord("¡"), ord("¬") + 1)) +
                 list(range(ord("®"), ord("ÿ") + 1)))
    order = printable[:]
    chars = printable[:]
    shifted = 0
    for b in range(256):
        if b not in printable:
            order.append(b)
            chars.append(256 + shifted)
            shifted += 1
    return {b: chr(c) for b, c in zip(order, chars)}


class Reference:
    def __init__(self):
        lines = gzip.open(MERGES).read().decode("utf-8").split("\n")[1:48894 + 1]
        merges = [tuple(line.split()) for line in lines]
        self.alphabet = byte_alphabet()
        vocab = list(self.alphabet.values())
        vocab += [v + "</w>" for v in vocab]
        vocab += ["".join(m) for m in merges]
        vocab += ["<|startoftext|>", "<|endoftext|>"]
        self.ids = {v: i for i, v in enumerate(vocab)}
        self.ranks = {m: i for i, m in enumerate(merges)}

    def bpe(self, word):
        if word in ("<|startoftext|>", "<|endoftext|>"):
            return [word]
        symbols = list(word[:-1]) + [word[-1] + "</w>"]
        while len(symbols) > 1:
            pairs = {(a, b) for a, b in zip(symbols, symbols[1:])}
            best = min(pairs, key=lambda p: self.ranks.get(p, float("inf")))
            if best not in self.ranks:
                break
            merged, i = [], 0
            while i < len(symbols):
                if i + 1 < len(symbols) and (symbols[i], symbols[i + 1]) == best:
                    merged.append(symbols[i] + symbols[i + 1])
                    i += 2
                else:
                    merged.append(symbols[i])
                    i += 1
            symbols = merged
        return symbols

    def encode(self, text):
        text = unicodedata.normalize("NFC", html.unescape(html.unescape(text)))
        text = regex.sub(r"\s+", " ", text).strip().lower()
        ids = []
        for word in PATTERN.findall(text):
            word = "".join(self.alphabet[b] for b in word.encode("utf-8"))
            ids += [self.ids[s] for s in self.bpe(word)]
        return [self.ids["<|startoftext|>"]] + ids + [self.ids["<|endoftext|>"]]


EXTRA_TEXTS = [
    # punctuation
    "Wait!!! What?!... (really) [yes] {no} <maybe> #tag @user $5 %d ^_^ ~ `code` |pipe|",
    "a--b, c;d: e/f\\g 'single' \"double\" -- end.",
    "it's they're we've I'm you'll he'd isn't 'S 'LL",
    "don't'''s 's''t rock'n'roll",
    # numbers
    "3.14159 1,000,000 2026-12-12 10:45pm 1st 2nd 3rd 0x1F 1e-9",
    "Roman Ⅻ, superscript x² and fractions ½ ¾, Arabic-Indic ٣٤",
    # accents, decomposed forms, other scripts
    "naïve café résumé Ångström Œuvre façade jalapeño",
    "cafe\u0301 nai\u0308ve A\u030angstro\u0308m",
    "STRASSE straße ΟΔΟΣ ΚΑΙ ΣΟΦΟΣ. Σ İSTANBUL ǅemal",
    "Москва, Київ; Ελληνικά; עברית; العربية; हिन्दी; 日本語のテキスト; 한국어",
    # emoji and symbols
    "😀😃 person 👋🏽 waving, family 👨‍👩‍👧, flag 🇯🇵, heart ❤️, 100% 🔥",
    "♥ ★ → ∞ ≠ © ® ™ € £ ¥",
    # HTML entities, as html.unescape reads them (twice)
    "Tom &amp; Jerry &lt;3 &quot;quoted&quot; &#39;apos&#39; &#x1F600; &copy 2024",
    "&amp;amp; &amp;lt; &notit; &notin; &nbsp;x &#0; &#128; &#150; &#xD800; &#1114112; &#1; &foo; &;",
    "&AMP &ampx &Aacute &aacuteness &#65&#x42;&#X43 &#x; &# &",
    # white space of every kind
    "  leading\ttabs\nnew\r\nlines\u00a0nbsp\u3000ideographic\u2028ls\u2003em  ",
    "zero\u200bwidth\u200djoiner soft\u00adhyphen\u0345ypogegrammeni",
    # special tokens written in the text
    "<|startoftext|>hello<|endoftext|> <|ENDOFTEXT|> x!<|endoftext|> <|endoftext",
    # a long sentence (more than 75 ids) and long words
    " ".join(["the person walks forward slowly, turns around and waves with both hands"] * 8),
    "supercalifragilisticexpialidocious antidisestablishmentarianism " + "a" * 300,
    "pneumonoultramicroscopicsilicovolcanoconiosis" * 6,
    "",
    "   ",
    "!",
]

EXTRA_BYTES = [
    b"caf\xc3",                      # truncated two-byte sequence at the end
    b"\xff\xfe bom and \xc0\xaf overlong",
    b"surrogate \xed\xa0\x80 and past max \xf4\x90\x80\x80 here",
    b"mixed \xe2\x82 euro \xe2\x82\xac ok \x80\x80 lone continuation",
]


def main():
    ref = Reference()
    fixture = os.path.join(HERE, "data", "clip_tokenizer_cases.jsonl")
    with open(fixture, encoding="utf-8") as f:
        for line in f:
            case = json.loads(line)
            got = ref.encode(case["text"])
            assert got == case["ids"], (case["text"], got, case["ids"])
    out = os.path.join(HERE, "data", "reference_cases.jsonl")
    with open(out, "w", encoding="utf-8") as f:
        for text in EXTRA_TEXTS:
            f.write(json.dumps({"text": text, "ids": ref.encode(text)}, ensure_ascii=True) + "\n")
        for raw in EXTRA_BYTES:
            text = raw.decode("utf-8", "replace")
            f.write(json.dumps({"utf8_hex": raw.hex(), "ids": ref.encode(text)}) + "\n")
    print("reproduced %s; wrote %s" % (fixture, out))


if __name__ == "__main__":
    main()
