# One execution or replay of a movement, as exported to bags on /teach/execution.
Header header                 # stamp = t_start
uint16 trial
uint8 movement                # 1 | 2
bool replay
float64 t_start               # wall clock [s]
float64 t_end                 # wall clock [s]
float64 speed                 # speed factor used
MovementOutcome outcome       # known=false with the real arm
