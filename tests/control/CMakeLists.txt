# tests of control: filled in by their owner
