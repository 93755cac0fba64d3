# The task tools of the dissertation's task examples.
names: [pencil, computer_mouse, power_adapter, tote_tool]
