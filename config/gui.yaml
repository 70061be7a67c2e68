# Participant GUI and experimenter panel (jaco_teach.gui.settings reads and checks this file).
# Sizes are for a participant sitting about 1.5 m from a 24" screen; lab staff may scale them here.

font_pt: 20            # [pt] body text, buttons, slider labels
heading_pt: 28         # [pt] "Bewegung 1", "Durchgang k von 40"
button_min_height: 64  # [px] every push button and toggle (large targets, also for touch screens)
# [px] size of a window that is not full screen (clipped to its screen's free area). On any screen the
# text is scaled down (to 0.6 at most) until the window fits without overlapping or cut controls
# (gui/fit.py); full screen (gui.launch fullscreen:=true) uses the whole screen.
window_width: 1400
window_height: 900     # [px]

# Speed slider: the range comes from the teach node (SessionState speed_min..speed_max, the
# learner's configuration); this is only the step of one slider notch (arrow key).
speed_step: 0.1        # [-] speed factor per slider step
slider_settle_ms: 300  # [ms] arrow keys on a slider: send the value once they rest this long
