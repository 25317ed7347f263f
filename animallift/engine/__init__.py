"""animallift.engine"""
