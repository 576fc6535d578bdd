"""What is in view, as the conversation sees it: recognition and matching.

:class:`View` answers "which object in view fits this description, and how
sure am I?" from perception, the appearance port and the memory of objects
taught before. It knows nothing of phrasing or states.
"""

from __future__ import annotations

from teachbot.dialogue.ports import AppearancePort, Memory, PerceptionPort, SeenObject
from teachbot.types import ObjectDescription


class View:
    """Objects in view, their labels and how well they fit a description.

    Parameters
    ----------
    store : Memory
    perception : PerceptionPort
    appearance : AppearancePort, optional
    """

    def __init__(
        self, store: Memory, perception: PerceptionPort, appearance: AppearancePort | None = None
    ) -> None:
        self.store = store
        self.perception = perception
        self.appearance = appearance
        self._recognised: dict[tuple[str, str | None, str | None], tuple[str, float] | None] = {}
        self._kinds: dict[str, str | None] = {}

    @property
    def decides_unknown(self) -> bool:
        """True when the appearance port's None is a calibrated "unknown" (the
        robot's camera ensemble), not "nothing learned yet"."""
        return bool(getattr(self.appearance, "decides_unknown", False))

    def kind_concept(self, obj: SeenObject) -> str | None:
        """The memory's concept for the 3-D kind perception gave ("mug" -> cup), or None."""
        if not obj.kind:
            return None
        if obj.kind not in self._kinds:
            concept = self.store.concept_for_word(obj.kind, "en")
            if concept is None and self.store.has_concept(obj.kind):
                concept = obj.kind
            self._kinds[obj.kind] = concept
        return self._kinds[obj.kind]

    def kind_fits(self, obj: SeenObject, type: str) -> bool | None:
        """Whether the seen kind is a ``type`` (True / False), None when perception
        gave no kind the memory knows."""
        concept = self.kind_concept(obj)
        if concept is None:
            return None
        return concept == type or self.store.is_a(concept, type)

    def visible(self) -> list[SeenObject]:
        return list(self.perception.visible_objects())

    def recognise(self, obj: SeenObject) -> tuple[str, float] | None:
        """The label of an object in view (memoised within a turn until something is
        learned): the appearance port first, then memory of objects with the same
        colour and shape."""
        key = (obj.id, obj.colour, obj.shape)
        if key not in self._recognised:
            self._recognised[key] = self._recognise_now(obj)
        return self._recognised[key]

    def forget(self) -> None:
        """Drop memoised recognitions (after learning, and at each turn)."""
        self._recognised = {}

    def _recognise_now(self, obj: SeenObject) -> tuple[str, float] | None:
        if self.appearance is not None:
            result = self.appearance.recognise(obj)
            if self.decides_unknown:
                # The ensemble decided (a calibrated unknown included): colour and
                # shape memory must not overrule it with a guess.
                return result
            if result is not None and result[1] >= 0.5:
                return result
        if obj.colour is None and obj.shape is None:
            return None
        remembered = [
            o for o in self.store.objects(colour=obj.colour, shape=obj.shape) if o.type != "thing"
        ]
        if remembered:
            labels = {o.type for o in remembered}
            return remembered[0].type, 1.0 / len(labels)
        return None

    def matches(self, desc: ObjectDescription) -> tuple[list[SeenObject], bool]:
        """Objects in view fitting ``desc``, best first, and whether the robot is sure."""
        found, level = self.graded_matches(desc)
        return found, level >= 2

    def graded_matches(self, desc: ObjectDescription) -> tuple[list[SeenObject], int]:
        """Objects in view fitting ``desc``, best first, with the evidence level:
        4 perception sees the kind and recognition names the type, 3 recognised
        (learned appearance or remembered object) or the kind seen, 2 colour and shape
        both fit what is known of the type (or no type asked), 1 one of them fits,
        0 nothing known about the type's look."""
        scored: list[tuple[int, SeenObject]] = []
        type_known = desc.type not in (None, "thing")
        props = self.store.properties(desc.type) if type_known else {}  # type: ignore[arg-type]
        # Recognition may move the arm for views: only ask it when it could say
        # the type asked for (something of that type was taught).
        taught = type_known and bool(self.store.objects(type=desc.type))
        for obj in self.visible():
            if desc.colour and obj.colour != desc.colour:
                continue
            if desc.shape and obj.shape != desc.shape:
                continue
            if desc.size and obj.size and obj.size != desc.size:
                continue
            score = 2
            if type_known:
                kind_fits = self.kind_fits(obj, desc.type)  # type: ignore[arg-type]
                if kind_fits:
                    scored.append((3, obj))  # perception sees that kind ("the black can")
                    continue
                label = self.recognise(obj) if taught or kind_fits is None else None
                if label is not None and self.store.is_a(label[0], desc.type):  # type: ignore[arg-type]
                    score = 3
                elif label is not None and label[1] >= 0.99:
                    continue  # confidently something else
                elif kind_fits is False:
                    continue  # another kind: never an orange cube as "the orange ball"
                else:
                    expected_colour = (props.get("colour") or [None])[0]
                    expected_shape = (props.get("shape") or [None])[0]
                    if (expected_colour and obj.colour and expected_colour != obj.colour) or (
                        expected_shape and obj.shape and expected_shape != obj.shape
                    ):
                        continue
                    score = sum(
                        1
                        for known, seen in (
                            (desc.colour or expected_colour, obj.colour),
                            (desc.shape or expected_shape, obj.shape),
                        )
                        if known is not None and known == seen
                    )
            scored.append((score, obj))
        if not scored:
            return [], 0
        of_kind = [i for i, (score, o) in enumerate(scored) if score == 3 and o.kind]
        if taught and len(of_kind) > 1:
            # Of two mugs, the one recognised as the taught "my mug" comes first
            # (asked only then: each recognition may move the arm for views).
            for i in of_kind:
                label = self.recognise(scored[i][1])
                if label is not None and self.store.is_a(label[0], desc.type):  # type: ignore[arg-type]
                    scored[i] = (4, scored[i][1])
        best = max(s for s, _ in scored)
        chosen = [o for s, o in scored if s == best]
        chosen.sort(key=lambda o: (o.position[0], o.position[1]))
        return chosen, best

    def alternatives(self, desc: ObjectDescription) -> list[SeenObject]:
        """What is in view instead of ``desc`` when nothing fits it: objects of the
        asked colour (another kind), else of the asked kind (another colour)."""
        objects = self.visible()
        if desc.colour:
            same_colour = [o for o in objects if o.colour == desc.colour]
            if same_colour:
                return sorted(same_colour, key=lambda o: o.position[0])
        if desc.type not in (None, "thing"):
            same_kind = [o for o in objects if self.kind_fits(o, desc.type)]  # type: ignore[arg-type]
            return sorted(same_kind, key=lambda o: o.position[0])
        return []

    def in_focus(self, desc: ObjectDescription | None = None) -> SeenObject | None:
        """The object "this" refers to: the one matching ``desc``, else the only
        or the most central, largest object in view."""
        objects = self.visible()
        if desc is not None and desc.type not in (None, "thing"):
            # "this is my mug": the mug perception sees, when it sees one.
            of_kind = [o for o in objects if self.kind_fits(o, desc.type)]  # type: ignore[arg-type]
            objects = of_kind or objects
        if desc is not None and (desc.colour or desc.shape):
            # A slot perception could not tell (no shape model, say) does not
            # rule an object out; one that contradicts the description does.
            def fits(obj: SeenObject) -> int | None:
                score = 0
                for wanted, seen in ((desc.colour, obj.colour), (desc.shape, obj.shape)):
                    if wanted is None:
                        continue
                    if seen is not None and seen != wanted:
                        return None
                    score += seen == wanted
                return score

            scored = [(fits(o), o) for o in objects]
            candidates = [(score, o) for score, o in scored if score is not None]
            if not candidates:
                return None
            best = max(score for score, _ in candidates)
            objects = [o for score, o in candidates if score == best]
        if not objects:
            return None
        return min(
            objects, key=lambda o: abs(o.position[0] - 0.5) + abs(o.position[1] - 0.5) - o.area
        )
