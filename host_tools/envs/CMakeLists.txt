# Owned by the host_tools/envs work; filled in by its issue.
