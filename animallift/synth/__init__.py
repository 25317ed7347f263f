"""animallift.synth"""
