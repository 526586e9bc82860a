"""The test process is a training process: the same process-wide settings as every entry point."""

from asrd.process import configure_training_process

configure_training_process()
