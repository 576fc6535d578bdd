"""``teachbot chat``: talk to the robot (interactive prompt or a script of utterances)."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from teachbot.config import Settings


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "chat",
        help="talk to the robot in English or Arabic (teach, find, ask where things are)",
        description="Talk to the robot in English or Arabic: describe the scene, teach it "
        "objects ('this is a red ball'), ask 'what is this?', 'find the red ball', 'bring the "
        "ball', 'where is the ball?', teach places ('the ball is in the kitchen') and new "
        "words. What it learns is stored in the knowledge database and survives restarts. "
        "Say 'cancel' to drop a question, 'stop' to stop.",
        epilog="Examples: teachbot chat --scene demo;  teachbot chat --script "
        "examples/dialogues/teach_en.txt --scene demo --json;  teachbot chat --scene photo.png "
        "--lang ar",
    )
    p.add_argument(
        "--lang",
        choices=("en", "ar"),
        default="en",
        help="reply language when an utterance has no letters to tell (each utterance is "
        "otherwise answered in its own language); default en",
    )
    p.add_argument(
        "--db",
        metavar="URL",
        help="SQLAlchemy database URL of the memory (default: settings knowledge.db_url, "
        "sqlite:///var/teachbot.db); 'sqlite://' for a throw-away memory",
    )
    p.add_argument(
        "--scene",
        metavar="IMAGE|sim|camera[:DEV|:PATH|:URL]|demo|none",
        default="none",
        help="what the robot sees: an image file (objects found by the vision pipeline), "
        "'sim' (the MuJoCo head camera), 'camera' (a USB camera, a video file or a stream: "
        "hold objects up to it; no arm), 'demo' (three scripted objects with a pretend arm) "
        "or 'none' (default)",
    )
    p.add_argument(
        "--script",
        metavar="FILE",
        help="read utterances from FILE, one a line (blank lines "
        "and lines starting with # are skipped), instead of prompting; '-' reads stdin",
    )
    p.add_argument(
        "--json",
        action="store_true",
        help="with --script: print one JSON object per turn "
        "(utterance, language, intent, object, unknown_words, state, reply, learned, "
        "referent: the object under discussion {id, description, ...} or null, "
        "action: the last action's result {name, target, ok, cause, imagined} or null)",
    )
    p.add_argument(
        "--machine",
        action="store_true",
        help="print the dialogue's states and transitions as a Mermaid diagram and exit",
    )
    p.add_argument("--speaker", metavar="NAME", help="your name, stored with what you teach")
    memory = p.add_argument_group("memory (instead of chatting)")
    memory.add_argument(
        "--export",
        metavar="FILE",
        help="write the whole memory of --db as JSON to FILE ('-' for stdout) and exit",
    )
    memory.add_argument(
        "--import",
        dest="import_",
        metavar="FILE",
        help="merge the JSON memory in FILE into "
        "--db and exit (with --replace: replace the memory by it)",
    )
    memory.add_argument("--replace", action="store_true", help="with --import: replace, not merge")
    memory.add_argument(
        "--salvage",
        metavar="FILE",
        help="read what is readable of a damaged SQLite memory --db (read-only) and write it "
        "to FILE as an export, then exit; import it into a new memory with --import",
    )
    p.add_argument("--seed", type=int, default=None, metavar="N",
                   help="with --scene sim: which seeded scene (default: settings sim.seed, 0)")
    p.add_argument("--nodes", action="store_true",
                   help="talk to the robot started by 'teachbot up' (its parts as Zenoh nodes)")
    p.add_argument("--nodes-config", metavar="TOML",
                   help="with --nodes: a file with a [nodes] table (endpoints, robot name)")
    voice = p.add_argument_group("voice")
    voice.add_argument("--voice", action="store_true",
                       help="speak every reply (espeak-ng; MBROLA for Arabic when installed) and, "
                       "without --script or --listen, listen to the microphone (English only)")
    voice.add_argument("--listen", nargs="+", metavar="WAV",
                       help="take the utterances from these WAV files (cut by voice activity) "
                       "instead of typing; English only: no Arabic speech model ships")
    voice.add_argument("--speak-to", metavar="DIR",
                       help="also write every spoken reply to DIR/reply-NNN.wav")
    p.add_argument(
        "--timeout",
        type=float,
        default=60.0,
        metavar="SECONDS",
        help="how long a question waits for an answer (default 60)",
    )
    p.set_defaults(func=run)


def _script_lines(source: str) -> list[str]:
    if source == "-":
        text = sys.stdin.read()
    else:
        path = Path(source)
        if not path.is_file():
            raise ValueError(f"--script: no such file {source!r}")
        text = path.read_text(encoding="utf-8")
    lines = []
    for raw in text.splitlines():
        line = raw.strip()
        if line and not line.startswith("#"):
            lines.append(line)
    return lines


def run(args: argparse.Namespace, settings: Settings) -> int:
    from teachbot.agent.controller import Controller

    if args.machine:
        from teachbot.agent.dialogue_chart import dialogue_diagram

        print(dialogue_diagram())
        return 0
    if args.json and not (args.script or args.listen):
        print("teachbot chat: --json needs --script FILE or --listen WAV", file=sys.stderr)
        return 2
    if args.nodes and (args.salvage or args.export or args.import_):
        return _node_memory(args)
    if args.salvage:
        return _salvage(args, settings)
    if args.export or args.import_:
        return _memory(args, settings)
    controller: Any  # a Controller, or a RemoteController over the nodes: the same calls
    try:
        lines = _script_lines(args.script) if args.script else None
        if args.nodes:
            import os

            from teachbot.nodes.client import open_remote
            from teachbot.nodes.options import nodes_config_file

            controller = open_remote(os.environ, nodes_config=nodes_config_file(args))
            _say_node_memory(controller)
        else:
            controller = Controller.open(
                args.db or settings.knowledge.db_url,
                scene=args.scene,
                language=args.lang,
                speaker=args.speaker,
                min_area_fraction=settings.vision.min_area_fraction,
                gl_backend=settings.sim.gl_backend,
                timeout_s=args.timeout,
                seed=getattr(args, "seed", None),
                settings=settings,
            )
    except ValueError as exc:
        print(f"teachbot chat: {exc}", file=sys.stderr)
        return 2
    speaker = None
    if args.voice or args.speak_to:
        try:
            speaker = _speaker(args)
        except ValueError as exc:
            controller.close()
            print(f"teachbot chat: {exc}", file=sys.stderr)
            return 2
    try:
        with controller:
            if args.listen or (args.voice and lines is None):
                return _run_voice(controller, args, speaker)
            if lines is not None:
                return _run_script(controller, lines, as_json=args.json, speaker=speaker)
            return _run_interactive(controller, speaker=speaker)
    finally:
        if speaker is not None:
            speaker.close()
            _report_speech(speaker, args)


def _node_memory(args: argparse.Namespace) -> int:
    """--export with --nodes: the knowledge node's memory, not a local one."""
    import os

    from teachbot.nodes.client import export_node_memory
    from teachbot.nodes.config import load_nodes_settings
    from teachbot.nodes.options import nodes_config_file

    if args.salvage or args.import_:
        print("teachbot chat: --import and --salvage work on a --db in this process; with "
              "--nodes, stop the robot and run them where the knowledge node's database is",
              file=sys.stderr)
        return 2
    try:
        nodes = load_nodes_settings(nodes_config_file(args), environ=os.environ)
        text = export_node_memory(nodes, None if args.export == "-" else args.export)
    except (OSError, ValueError) as exc:
        print(f"teachbot chat: {exc}", file=sys.stderr)
        return 2
    if args.export == "-":
        print(text)
    else:
        print(f"wrote {args.export} (the memory of robot {nodes.robot!r}'s knowledge node)",
              file=sys.stderr)
    return 0


def _say_node_memory(controller) -> None:
    """Which memory a robot of nodes uses: the knowledge node's, not this machine's default."""
    from teachbot.interfaces.cli import memory_line
    from teachbot.nodes.bus import NodeUnavailable

    try:
        url = controller.memory_url()
    except NodeUnavailable as exc:
        print(f"teachbot: the knowledge node did not say its memory ({exc})", file=sys.stderr)
        return
    line = memory_line(url, url).rsplit(" (", 1)[0]
    print(f"teachbot: {line} (the knowledge node's, robot {controller.settings.robot!r})",
          file=sys.stderr)


def _speaker(args: argparse.Namespace):
    from teachbot.agent.voice_io import open_speaker

    speaker = open_speaker(args.speak_to)  # ValueError saying why it cannot speak
    if not speaker.can_play and not args.speak_to:
        print("teachbot chat: no audio device here, replies are not played "
              "(use --speak-to DIR to keep them as WAV files)", file=sys.stderr)
    return speaker


def _report_speech(speaker, args: argparse.Namespace) -> None:
    failed = [r for r in speaker.spoken if r.error]
    if failed:
        print(f"teachbot chat: {len(failed)} repl(ies) not spoken: {failed[0].error}",
              file=sys.stderr)
    if args.speak_to:
        written = sum(1 for r in speaker.spoken if r.wav is not None)
        print(f"teachbot chat: {written} spoken repl(ies) in {args.speak_to}", file=sys.stderr)


def _say(speaker, turn) -> None:
    if speaker is not None and turn.reply:
        speaker.say(turn.reply, turn.language)


def _turn_json(controller, turn) -> str:
    data = turn.to_dict()
    truth = controller.truth() if hasattr(controller, "truth") else None
    if truth is not None:
        data["truth"] = truth
    return json.dumps(data, ensure_ascii=False)


def _typed_line(prompt: str) -> str | None:
    print(f"robot> {prompt}", flush=True)
    try:
        return input("type it> ")
    except EOFError:
        return None


def _run_voice(controller, args: argparse.Namespace, speaker) -> int:
    from teachbot.agent.voice import VoiceConversation
    from teachbot.agent.voice_io import SpeechUnavailable, open_microphone, wav_utterances

    talk = VoiceConversation(controller, speaker=speaker, language=args.lang)
    try:
        if args.listen:
            source = wav_utterances(args.listen)
        else:
            microphone = open_microphone()
            print(f"listening on {microphone.device_name} (Ctrl-C to stop)", file=sys.stderr)
            source = microphone.utterances()
        typed = _typed_line if sys.stdin.isatty() else None  # a name the ears cannot hear yet
        for audio in source:
            spoken = talk.respond_to(audio, typed=typed)
            heard = spoken.heard.text or "(not caught)"
            if args.json:
                data = json.loads(_turn_json(controller, spoken.turn)) if spoken.turn else {
                    "reply": spoken.reply, "state": controller.state}
                data["heard"] = spoken.heard.text
                data["confidence"] = round(spoken.heard.recognition.confidence, 4)
                print(json.dumps(data, ensure_ascii=False), flush=True)
            else:
                print(f"(heard) {heard}\nrobot> {spoken.reply}", flush=True)
    except (ValueError, SpeechUnavailable) as exc:
        print(f"teachbot chat: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 0
    return 0


def _memory(args: argparse.Namespace, settings: Settings) -> int:
    from teachbot.agent.memory_file import exchange_memory

    to_file = args.export if args.export and args.export != "-" else None
    try:
        done = exchange_memory(args.db or settings.knowledge.db_url, import_from=args.import_,
                               replace=args.replace, export=bool(args.export),
                               export_to=to_file)
    except (OSError, ValueError) as exc:
        print(f"teachbot chat: {exc}", file=sys.stderr)
        return 2
    if done.imported is not None:
        print(json.dumps({"imported": done.imported}))
    if to_file:  # atomic: a failed write leaves an older backup at FILE whole
        print(f"wrote {args.export}", file=sys.stderr)
    elif done.exported is not None:
        print(done.exported)
    return 0


def _salvage(args: argparse.Namespace, settings: Settings) -> int:
    from teachbot.agent.memory_file import salvage_memory

    try:
        report = salvage_memory(args.db or settings.knowledge.db_url, args.salvage)
    except (OSError, ValueError) as exc:
        print(f"teachbot chat: {exc}", file=sys.stderr)
        return 2
    print(json.dumps(report, ensure_ascii=False))
    lost = bool(report.get("unreadable")) or bool(report.get("dropped"))
    print(f"wrote {args.salvage}" + (" (some rows could not be read: see the report)"
                                     if lost else ""), file=sys.stderr)
    return 0


def _run_script(controller, lines: list[str], *, as_json: bool, speaker=None) -> int:
    from tqdm import tqdm

    failed = []
    for line in tqdm(lines, desc="turns", unit="turn", file=sys.stderr, disable=len(lines) < 50):
        turn = controller.respond(line)
        _say(speaker, turn)
        if turn.error:
            failed.append(line)
            print(f"teachbot chat: turn failed on {line!r}: {turn.error}", file=sys.stderr)
        if as_json:
            print(_turn_json(controller, turn), flush=True)
        else:
            print(f"> {line}\n{turn.reply}", flush=True)
    if failed:  # a script whose turn failed must not look like a success
        print(f"teachbot chat: {len(failed)} of {len(lines)} turn(s) failed; nothing of those "
              "turns was stored", file=sys.stderr)
        return 1
    return 0


def _read_line(controller) -> str:
    """One line from the user. At a terminal, a question that waits too long is
    dropped with a polite note while the prompt waits (the dialogue's ``tick``)."""
    if not sys.stdin.isatty():
        return input("you> ")
    import select

    print("you> ", end="", flush=True)
    while True:
        ready, _, _ = select.select([sys.stdin], [], [], 0.5)
        if ready:
            line = sys.stdin.readline()
            if line == "":
                raise EOFError
            return line
        note = controller.dialogue.tick()
        if note:
            print(f"\nrobot> {note}\nyou> ", end="", flush=True)


def _run_interactive(controller, *, speaker=None) -> int:
    print(controller.greeting(), flush=True)
    while True:
        try:
            line = _read_line(controller)
        except EOFError:
            print()
            return 0
        line = line.strip()
        if not line:
            continue
        if line in {"/quit", "/exit", "quit", "exit"}:
            return 0
        turn = controller.respond(line)
        _say(speaker, turn)
        print(f"robot> {turn.reply}", flush=True)
        if turn.error:
            print(f"(internal error: {turn.error})", file=sys.stderr)
