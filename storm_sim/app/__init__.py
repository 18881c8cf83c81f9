"""The application: the ``storm`` command line and the demo job."""
