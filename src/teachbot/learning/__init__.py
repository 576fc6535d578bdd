"""teachbot.learning."""
