# tests of loop: filled in by their owner
