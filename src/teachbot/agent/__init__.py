"""teachbot.agent."""
