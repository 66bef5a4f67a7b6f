# (filled in by the dynamic_reconfigure part)
