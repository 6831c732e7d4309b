# cli: filled in by later steps
