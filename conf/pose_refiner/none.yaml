# No task-aware refinement: the object estimator's poses are used as they are.
name: none
