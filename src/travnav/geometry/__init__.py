"""travnav.geometry"""
