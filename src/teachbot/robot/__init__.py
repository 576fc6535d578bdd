"""teachbot.robot."""
