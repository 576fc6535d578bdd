"""teachbot.robot.hardware."""
