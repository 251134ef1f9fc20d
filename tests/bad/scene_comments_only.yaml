# Only comments: no keys at all.
