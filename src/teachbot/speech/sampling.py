"""Sentences drawn from the conversation grammar, for the large speech round trip.

:func:`sample_commands` expands the voice channel's templates
(for example the chat's, ``teachbot.agent.voice.CONVERSATION_TEMPLATES``) with a seeded random
generator: ``<slot>`` takes a word the lexicon has, ``[...]`` is kept or left
out, ``(a | b)`` picks one. Different seeds give the tuning set and the
held-out set, so no sentence of the held-out set was looked at while tuning.
"""

from __future__ import annotations

import random
import re
from collections.abc import Mapping, Sequence


def _expand(template: str, words: Mapping[str, Sequence[str]], rng: random.Random) -> str:
    """One random sentence of a template (JSGF subset: <slot>, [opt], (a | b))."""

    def group(text: str, pos: int, close: str) -> tuple[list[list[str]], int]:
        alternatives: list[list[str]] = [[]]
        while pos < len(text):
            ch = text[pos]
            if ch == close:
                return alternatives, pos + 1
            if ch == "|":
                alternatives.append([])
                pos += 1
            elif ch in "([":
                inner, pos = group(text, pos + 1, ")" if ch == "(" else "]")
                if ch == "(" or rng.random() < 0.5:
                    alternatives[-1].append(" ".join(rng.choice(inner)))
            elif ch == "<":
                end = text.index(">", pos)
                alternatives[-1].append(rng.choice(list(words[text[pos + 1:end]])))
                pos = end + 1
            elif ch.isspace():
                pos += 1
            else:
                m = re.match(r"[^\s()\[\]|<]+", text[pos:])
                assert m is not None
                alternatives[-1].append(m.group(0))
                pos += len(m.group(0))
        return alternatives, pos

    alternatives, _ = group(template, 0, "\0")
    return " ".join(" ".join(rng.choice(alternatives)).split())


def sample_commands(words: Mapping[str, Sequence[str]], templates: Sequence[str], n: int,
                    seed: int) -> list[str]:
    """``n`` distinct sentences of the templates (templates taken in turn), seeded."""
    rng = random.Random(seed)
    usable = [t for t in templates if all(words.get(s) for s in re.findall(r"<(\w+)>", t))]
    out: list[str] = []
    seen: set[str] = set()
    attempts = 0
    while len(out) < n and attempts < 50 * n:
        sentence = _expand(usable[attempts % len(usable)], words, rng)
        attempts += 1
        if sentence and sentence not in seen:
            seen.add(sentence)
            out.append(sentence)
    return out
