# tests of the MuJoCo plant: filled in by their owner
