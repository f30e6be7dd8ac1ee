# Filled in by the loop and identification issues.
