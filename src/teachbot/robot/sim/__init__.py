"""teachbot.robot.sim."""
