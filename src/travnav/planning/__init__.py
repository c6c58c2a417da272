"""travnav.planning"""
