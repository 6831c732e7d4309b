# planner: filled in by later steps
