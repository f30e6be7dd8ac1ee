# tests of presets: filled in by their owner
