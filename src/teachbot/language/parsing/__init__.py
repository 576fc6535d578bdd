"""Utterance -> :class:`teachbot.types.Command`, for English and Arabic.

One stage per module: :mod:`.tokens` (tagging), :mod:`.intent` (the rules
below), :mod:`.fill` / :mod:`.slots` / :mod:`.places` (object slots),
:mod:`.heads` (head noun), :mod:`.sequence` (sequences, corrections, motion),
:mod:`.problem` (what was not understood), :mod:`.entry` (``parse``);
:mod:`.grammar` holds the shared tables.

The grammar is small and shared by both languages: each token is tagged
either with a function role (determiner, demonstrative, copula, preposition,
politeness, ...) or with its lexicon senses (verb, question word, colour,
type, place, ...). Then, first match wins:

1. a negated command ("don't grab it", لا تمسك الكرة) is never acted on:
   ``Intent.UNKNOWN`` with the verb in ``problem.understood``;
2. cancel words;
3. a leading yes / no (the rest still fills slots: "no, it is a cube"),
   unless a command follows ("no, find the ball"); verdicts ("that's
   correct", هذا صحيح); names ("my name is Ali", اسمي علي);
4. an imperative verb heading the utterance (seed 000 §2B imperative syntax,
   also after "please", "can you", "من فضلك", "هل يمكنك أن"; a leading "look,"
   / "انظر،" before a statement only draws attention);
5. questions: where (أين), what colour (ما لون), what (ما / ماذا), "what do
   you see" (describe), "do you see X" / هل ترى (find), "do you remember
   where ..." (where);
6. an imperative verb anywhere (free word order: "the red ball, find it");
7. yes / no questions: "is an apple a fruit?" (what + category), "is the
   ball in the kitchen?" (where), "is the ball red?" (what colour);
8. statements: "this is a red ball" / هذه كرة حمراء (teach), "the ball is in
   the kitchen" / الكرة في المطبخ (tell place), "a ball is used for playing" /
   الكرة تستخدم للعب (teach, function), "the ball is red" / الكرة حمراء (teach),
   "a gizmo is a kind of toy" / الزورب نوع من الألعاب (teach, category);
9. a bare phrase: an answer ("red", "in the kitchen", "Ali").

Anything else is ``Intent.UNKNOWN`` with a :class:`~teachbot.types.SyntaxProblem`.

Before these rules, two whole-utterance forms (issue 9 section 7):

* base motion: "turn left", "turn right 90 degrees", "move forward 20
  centimetres", "go back", لف يسارا، تقدم، ارجع -> ``Intent.DRIVE`` with
  ``Command.drive = BaseMotion(direction, amount)`` (metres / degrees;
  :mod:`teachbot.language.motion`);
* sequences: "move to the living room and grab the fork", اذهب إلى المطبخ وامسك
  الشوكة, "find the ball, then bring it" -> the first command with the next one
  in ``Command.then`` (``Command.steps()`` lists them). Going to a place is
  ``Intent.DRIVE`` with ``target_place`` set and ``drive`` None (the skill
  drives there); "go to the kitchen" alone is the same one-step command.

* corrections: "it's not an apple, it's a tomato", "that is not a cup but a
  bottle", ليست تفاحة بل كرة -> ``Intent.NO`` with the right name in ``object``
  (as "no, it is a ball").

A colour word before a noun or a shape is the colour ("the orange circle":
colour orange, word "circle"; "the orange" alone is the fruit).

Verbs read by what follows them: "take / grab X to PLACE" (خذ ... إلى) is
bring with ``target_place``; "leave / put / hang X in PLACE" (اترك / ضع / علق)
is put; "leave it" alone is release. An aside before a comma ("I'm cold,
bring me my jumper", أشعر بالبرد، أحضر لي ...) does not count; the object may
stand before the command ("I need my glasses, find them").

Open vocabulary (issue 9 section 6). ``object.word`` is always the user's own
head noun of the object (English: the last noun of the phrase, "my tv
remote" -> "remote"; Arabic: the first, as written without the article,
attached preposition or possessive, نظارتي -> نظارة), also when ``type`` is
a concept ("my mug": word "mug", type "cup"). A word with no concept is:

* a *known noun* when the household noun list of the vocabulary has it or,
  in English, lemminflect's dictionary (shipped in its wheel) lists it as a
  noun. In a command or question it is the object (``type`` None, ``word``
  set) or, after a preposition, the place (``target_place`` / ``place`` is
  the word itself: "put the keys in the garage" -> "garage"), and it is
  *not* in ``unknown_words``: it needs no meaning, only a look;
* otherwise an *unknown word*: it stays in ``unknown_words`` (and in
  ``problem``) even when it is the head noun, so ``object.word`` equal to an
  entry of ``unknown_words`` marks an unknown head noun ("find the zorb").

In naming statements and answers ("this is a phone") every word without a
concept stays in ``unknown_words``: it is a new name to learn.

Place statements: a place word as the subject ("the table is in the kitchen")
is ``object.type``; a second place holds the first ("on the table in the
kitchen": ``object.place`` table, ``target_place`` kitchen). A new word said to
be a kind or to have a use ("a gizmo is a toy") stays in ``unknown_words`` and
also names ``object.type``, so the dialogue can store the fact at once.
The object slots are filled from the words that are not the intent's own:
colour, shape, size and type words, and places after a preposition (in, on,
في, على, or an attached ب / ل). Slot values are concept ids of the lexicon.
"""

from teachbot.language.parsing.entry import parse
from teachbot.language.parsing.tokens import Token, tokenize

__all__ = ["Token", "parse", "tokenize"]
