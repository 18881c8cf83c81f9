"""Mobility and constraint analysis (STORM Sec. II-E, III): one configuration or a batch."""
