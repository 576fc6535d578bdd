"""teachbot.speech."""
