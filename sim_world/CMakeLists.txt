# sim_world: filled in by later steps
