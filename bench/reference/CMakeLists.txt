# The hand-fused reference loop (added by its sources).
