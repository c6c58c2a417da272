"""travnav.io"""
