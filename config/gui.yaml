# Participant GUI and experimenter panel (jaco_teach.gui.settings reads and checks this file).
# Sizes are for a participant sitting about 1.5 m from a 24" screen; lab staff may scale them here.

font_pt: 20            # [pt] body text, buttons, slider labels
heading_pt: 28         # [pt] "Bewegung 1", "Durchgang k von 40"
button_min_height: 64  # [px] every push button and toggle (large targets, also for touch screens)
window_width: 1400     # [px] initial size of the participant window
window_height: 900     # [px]

# Speed slider: the range comes from the teach node (SessionState speed_min..speed_max, the
# learner's configuration); this is only the step of one slider notch (arrow key).
speed_step: 0.1        # [-] speed factor per slider step
slider_settle_ms: 300  # [ms] arrow keys on a slider: send the value once they rest this long
