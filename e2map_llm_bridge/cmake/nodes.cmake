# (filled in by the nodes part)
