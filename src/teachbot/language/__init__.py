"""teachbot.language."""
