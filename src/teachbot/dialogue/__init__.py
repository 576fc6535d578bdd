"""teachbot.dialogue."""
