# Owned by the ports work; filled in by its issue.
