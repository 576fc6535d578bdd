"""The robot's window and remote: ``teachbot serve`` (FastAPI + uvicorn), its page and API.

:func:`teachbot.interfaces.web.app.create_app` builds the ASGI app over one
Controller; :mod:`.robot_access` is everything it does to the robot;
:mod:`.guard` the token, size and rate limits; :mod:`.teacher` the teacher's
panel for the tracking Q-learning.
"""
