# Filled in by the landmarks issue: defines crease_detect when have_detect.
