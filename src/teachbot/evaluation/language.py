"""``teachbot evaluate language``: intent and slot accuracy of the parser, per language."""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from teachbot.config import Settings
from teachbot.evaluation.progress import Progress, tracked
from teachbot.language.evaluate import (
    COMMAND_SPLITS,
    SLOTS,
    SPLITS,
    evaluate_commands,
    evaluate_rows,
    parse_command_rows,
    parse_rows,
)

__all__ = ["COMMAND_SPLITS", "LANGUAGES", "SETS", "SLOTS", "SPLITS", "LanguageParams",
           "LanguageReport", "LanguageScore", "evaluate_language"]

LANGUAGES = ("en", "ar")
SETS = ("all", "utterances", "commands")
_PROJECT_ROOT = Path(__file__).resolve().parents[4]
DEFAULT_DATA = Path("evaluation") / "language"

# evaluate_language measures and returns a LanguageReport; teachbot.interfaces.evaluate.language
# parses the options and prints (issue 11 §1).


@dataclass(frozen=True)
class LanguageParams:
    """What ``evaluate language`` scores.

    Parameters
    ----------
    set : str
        ``"utterances"`` (the labelled utterance sets), ``"commands"`` (the household
        command corpus) or ``"all"`` (both).
    data : Path or None
        Folder of ``utterances_<lang>.tsv`` and ``commands_<lang>.tsv``; None: the
        project's ``evaluation/language``.
    languages : tuple of str
        Languages to score, of :data:`LANGUAGES`.
    repeats : int
        Parses per utterance for the latency median (>= 1).
    """

    set: str = "all"
    data: Path | None = None
    languages: tuple[str, ...] = LANGUAGES
    repeats: int = 5

    def __post_init__(self) -> None:
        if self.set not in SETS:
            raise ValueError(f"set must be one of {', '.join(SETS)}, got {self.set!r}")
        if not isinstance(self.languages, tuple) or not self.languages \
                or any(lang not in LANGUAGES for lang in self.languages):
            raise ValueError(f"languages must be some of {', '.join(LANGUAGES)}, "
                             f"got {self.languages!r}")
        if isinstance(self.repeats, bool) or not isinstance(self.repeats, int) \
                or self.repeats < 1:
            raise ValueError(f"--repeats must be >= 1, got {self.repeats}")


@dataclass(frozen=True)
class LanguageScore:
    """One language's figures: ``utterances`` as :func:`evaluate_rows` gives them (per
    split, latency, failures as dicts, ``data``) and ``commands`` as
    :func:`evaluate_commands` does; None for a set not scored."""

    utterances: dict[str, Any] | None = None
    commands: dict[str, Any] | None = None

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {}
        if self.commands is not None:
            out["commands"] = self.commands
        out.update(self.utterances or {})
        return out


@dataclass(frozen=True)
class LanguageReport:
    """A :class:`LanguageScore` per language scored."""

    languages: dict[str, LanguageScore] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        """The ``--json`` object: language -> its utterance figures (and ``commands``)."""
        return {lang: score.to_dict() for lang, score in self.languages.items()}


def _data_dir(arg: Path | None) -> Path:
    if arg is not None:
        return arg
    if DEFAULT_DATA.is_dir():
        return DEFAULT_DATA
    return _PROJECT_ROOT / DEFAULT_DATA


def _tracker(stage: str, total: int,
             progress: Progress | None) -> Callable[[Iterable[Any]], Iterable[Any]] | None:
    """What :func:`evaluate_rows` takes as progress (a wrapper of its rows), or None."""
    if progress is None:
        return None
    return lambda items: tracked(items, stage, progress, total=total)


def evaluate_language(params: LanguageParams, settings: Settings | None = None, *,
                      progress: Progress | None = None) -> LanguageReport:
    """Score the parser on the utterance sets and / or the command corpus.

    Parameters
    ----------
    params : LanguageParams
        Which sets, folder, languages and latency repeats.
    settings : Settings, optional
        Not read (the sets live in the project); taken like every area's.
    progress : callable, optional
        ``progress(stage, done, total)`` per utterance, stage ``"language <lang>"``.

    Returns
    -------
    LanguageReport

    Raises
    ------
    ValueError
        A set asked for is missing from the folder, or a file of it is malformed.
    """
    data = _data_dir(params.data)
    results: dict[str, LanguageScore] = {}
    for lang in params.languages:
        commands = utterances = None
        if params.set in ("all", "commands"):
            path = data / f"commands_{lang}.tsv"
            if path.is_file():
                with path.open(encoding="utf-8") as handle_:
                    command_rows = parse_command_rows(handle_, source=str(path))
                commands = evaluate_commands(command_rows, lang)
                commands["data"] = str(path)
            elif params.set == "commands":
                raise ValueError(f"no command corpus at {path} (use --data DIR)")
        if params.set != "commands":
            path = data / f"utterances_{lang}.tsv"
            if not path.is_file():
                raise ValueError(f"no evaluation set at {path} (use --data DIR)")
            with path.open(encoding="utf-8") as handle_:
                rows = parse_rows(handle_, source=str(path))
            utterances = evaluate_rows(
                rows,
                repeats=params.repeats,
                progress=_tracker(f"language {lang}", len(rows), progress),
            )
            utterances["failures"] = [asdict(f) for f in utterances["failures"]]
            utterances["data"] = str(path)
        results[lang] = LanguageScore(utterances=utterances, commands=commands)
    return LanguageReport(results)
