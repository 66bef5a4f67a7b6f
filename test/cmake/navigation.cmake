# (filled in by the navigation part)
