"""teachbot.knowledge."""
