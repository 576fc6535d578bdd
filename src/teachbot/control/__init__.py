"""teachbot.control."""
