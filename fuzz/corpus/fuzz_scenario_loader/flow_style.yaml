{name: flow, duration: 2, commands: [{t: 0, vx: 0.1}], pushes: [], forces: [], controller: {sampling_time: 0.02, step_duration: 0.6}, lipm: {time_step: 0.001}}
