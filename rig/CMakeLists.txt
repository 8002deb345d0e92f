# rig
