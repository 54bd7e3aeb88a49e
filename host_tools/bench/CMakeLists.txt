# Owned by the host_tools/bench work; filled in by its issue.
