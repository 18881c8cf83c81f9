"""MuJoCo models built from mechanisms, and mechanisms read from MuJoCo models and files."""
