# Mistake: an empty file.
