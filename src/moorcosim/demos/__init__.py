"""Small self-contained demonstrations (the main job until the coupled runner exists)."""
