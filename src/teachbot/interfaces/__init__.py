"""teachbot.interfaces."""
