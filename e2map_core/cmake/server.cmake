# (filled in by the server part)
