"""teachbot.vision."""
