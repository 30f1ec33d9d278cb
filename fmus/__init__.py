"""FMU adapters (one file per FMU, no physics) and the build step; installed as moorcosim_fmus."""
