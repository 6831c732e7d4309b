# robot_agent: filled in by later steps
