// presets loader: filled in by its owner
