"""The story's step names and numbers (:class:`StoryParams`)."""

from __future__ import annotations

from dataclasses import dataclass

#: Step names in story order.
STEPS = ("describe", "teach", "recognise", "track", "carry", "speech")


@dataclass(frozen=True)
class StoryParams:
    """Numbers of the story (seconds are simulated unless said otherwise).

    Attributes
    ----------
    seed : int
        Scene seed.
    quick : bool
        Fewer own views, shorter tracking and no video (for tests).
    min_visible_pixels : int
        An object counts as visible in the head camera from this many pixels.
    track_seconds_needed : float
        Longest stretch the tracked object must stay in the arm camera.
    push_speed, push_seconds : float
        How fast (m/s) and for how long the person slides the tracked object sideways.
    turn_degrees : float
        Most the base turns before the recognition questions (and back after);
        less when more would take a taught object out of view.
    views : int, optional
        Own views per taught object when the appearance port takes views
        (default: the port's own number; 3 when quick).
    video_fps : float
        Head-camera video frames per simulated second during motion.
    speak : bool
        Speak each reply to a WAV file.
    size : (width, height)
        Head camera resolution.
    """

    seed: int = 7
    quick: bool = False
    min_visible_pixels: int = 40
    track_seconds_needed: float = 2.0
    push_speed: float = 0.02
    push_seconds: float = 4.0
    turn_degrees: float = 12.0
    views: int | None = None
    video_fps: float = 6.0
    speak: bool = True
    size: tuple[int, int] = (320, 240)
