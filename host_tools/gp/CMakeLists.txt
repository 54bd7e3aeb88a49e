# Owned by the host_tools/gp work; filled in by its issue.
