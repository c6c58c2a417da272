"""travnav.sim"""
