"""The library of registered mechanisms and the paper's worked examples."""
