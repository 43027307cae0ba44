# models: see README.md (to be filled by its issue)
