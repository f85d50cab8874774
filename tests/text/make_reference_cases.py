#!/usr/bin/env python3
"""Makes data/reference_cases.jsonl: more texts with the ids CLIP's tokenizer gives them.

The ids come from CLIP's simple_tokenizer algorithm written out here in Python with the same
libraries CLIP uses (the `regex` module, html, unicodedata). ftfy is not packaged for this
machine, so ftfy.fix_text's share is written out too, as the C++ tokenizer takes it
(runtime/text/README.md): html.unescape twice, ftfy 6's table-driven character fixes (terminal
escapes, C1 controls, Latin ligatures, character width, curly quotes, control characters), then
NFC; the texts avoid mojibake, which ftfy would repair and neither side does. Before writing
anything the script checks that it reproduces every line of data/clip_tokenizer_cases.jsonl
(ids from CLIP's own tokenizer).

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


LIGATURES = {"Ĳ": "IJ", "ĳ": "ij", "ﬀ": "ff", "ﬁ": "fi", "ﬂ": "fl", "ﬃ": "ffi", "ﬄ": "ffl",
             "ﬅ": "ſt", "ﬆ": "st"}
CONTROL = set(range(0x00, 0x09)) | {0x0B} | set(range(0x0E, 0x20)) | {0x7F} | set(
    range(0x206A, 0x2070)) | {0xFEFF} | set(range(0xFFF9, 0xFFFD)) | set(
        range(0x1D173, 0x1D17B)) | set(range(0xE0000, 0xE0080))


def ftfy_character_fixes(text):
    text = regex.sub(r"\x1b\[((?:\d|;)*)([a-zA-Z])", "", text)
    text = regex.sub(r"[\x80-\x9f]", lambda m: bytes([ord(m.group(0))]).decode(
        "windows-1252", errors="strict") if ord(m.group(0)) not in (0x81, 0x8D, 0x8F, 0x90, 0x9D)
                     else m.group(0), text)
    text = "".join(LIGATURES.get(c, c) for c in text)
    width = {0x3000: " "}
    for i in range(0xFF01, 0xFFF0):
        if unicodedata.normalize("NFKC", chr(i)) != chr(i):
            width[i] = unicodedata.normalize("NFKC", chr(i))
    text = text.translate(width)
    text = regex.sub("[\u02bc\u2018-\u201b]", "'", regex.sub("[\u201c-\u201f]", '"', text))
    return "".join(c for c in text if ord(c) not in CONTROL)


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
        text = ftfy_character_fixes(html.unescape(html.unescape(text)))
        text = unicodedata.normalize("NFC", text)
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
    # ftfy's character fixes
    "the person\u2019s \u201cjump\u201d \u2018high\u2019 \u201a\u201b\u201e\u201f \u02bcok",
    "\ufb01ne \ufb02ow \ufb03 \ufb05 \u0133 \uff26\uff55\uff4c\uff4c\uff57\uff49\uff44\uff54\uff48 \uff11\uff12\uff01 \uff76\uff9e \uffe3",
    "c1 \x91quoted\x92 \x85 \x80 \x81 ctl \x00a\x0bb\x1cc\x7fd\ufeffe\u206af bell\x07",
    "\x1b[36;44mcolour\x1b[0m plain \x1b[x",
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
