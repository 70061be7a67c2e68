<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE TS>
<TS version="2.1" language="en_GB" sourcelanguage="de_DE">
<context>
    <name>CentralPanel</name>
    <message>
        <location filename="../central_panel.py" line="118" />
        <source>sehr wenig</source>
        <translation>very little</translation>
    </message>
    <message>
        <location filename="../central_panel.py" line="118" />
        <source>wenig</source>
        <translation>little</translation>
    </message>
    <message>
        <location filename="../central_panel.py" line="118" />
        <source>mittel</source>
        <translation>medium</translation>
    </message>
    <message>
        <location filename="../central_panel.py" line="118" />
        <source>viel</source>
        <translation>much</translation>
    </message>
    <message>
        <location filename="../central_panel.py" line="119" />
        <source>sehr viel</source>
        <translation>very much</translation>
    </message>
    <message>
        <location filename="../central_panel.py" line="125" />
        <source>{name} (Stufe {k} von {n})</source>
        <translation>{name} (level {k} of {n})</translation>
    </message>
    <message>
        <location filename="../central_panel.py" line="136" />
        <source>Erkundung</source>
        <translation>Exploration</translation>
    </message>
    <message>
        <location filename="../central_panel.py" line="135" />
        <source>Wie stark die nächsten Bewegungen variieren (Pfeiltasten)</source>
        <translation>How much the next movements vary (arrow keys)</translation>
    </message>
    <message>
        <location filename="../central_panel.py" line="139" />
        <source>Geschwindigkeit</source>
        <translation>Speed</translation>
    </message>
    <message>
        <location filename="../central_panel.py" line="138" />
        <source>Wie schnell der Arm die Bewegungen ausführt (Pfeiltasten)</source>
        <translation>How fast the arm executes the movements (arrow keys)</translation>
    </message>
    <message>
        <location filename="../central_panel.py" line="129" />
        <source>{factor} × Normaltempo</source>
        <translation>{factor} × normal speed</translation>
    </message>
</context>
<context>
    <name>ExperimenterPanel</name>
    <message>
        <location filename="../experimenter.py" line="156" />
        <source>Versuchsleitung: Roboter-Minigolf</source>
        <translation>Experimenter: robot minigolf</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="157" />
        <source>Sitzung</source>
        <translation>Session</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="158" />
        <source>Teilnehmer-ID:</source>
        <translation>Participant ID:</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="159" />
        <source>Gruppe:</source>
        <translation>Group:</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="160" />
        <source>Arm:</source>
        <translation>Arm:</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="161" />
        <source>Journal:</source>
        <translation>Journal:</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="162" />
        <source>Fortschritt</source>
        <translation>Progress</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="163" />
        <source>Pause</source>
        <translation>Pause</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="164" />
        <source>Laufende Bewegung abbrechen und pausieren (Strg+P)</source>
        <translation>Cancel the running movement and pause (Ctrl+P)</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="165" />
        <source>Sitzung beenden</source>
        <translation>End session</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="166" />
        <source>Sitzung vorzeitig beenden; das Journal bleibt erhalten (Strg+Q)</source>
        <translation>End the session early; the journal is kept (Ctrl+Q)</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="167" />
        <source>Treffer markieren (aktuelles Paar)</source>
        <translation>Mark hits (current pair)</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="196" />
        <source>Treffer</source>
        <translation>Hit</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="171" />
        <source>Bewegung {n} hat eingelocht (Strg+{n})</source>
        <translation>Movement {n} holed the ball (Ctrl+{n})</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="172" />
        <source>Daneben</source>
        <translation>Missed</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="175" />
        <source>NOT-HALT (Esc)</source>
        <translation>EMERGENCY STOP (Esc)</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="176" />
        <source>Arm sofort anhalten und Sitzung pausieren</source>
        <translation>Stop the arm at once and pause the session</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="181" />
        <source>nicht gestartet</source>
        <translation>not started</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="182" />
        <source>neues Paar wird erzeugt</source>
        <translation>creating a new pair</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="183" />
        <source>Bewegung 1 läuft</source>
        <translation>movement 1 running</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="184" />
        <source>Bewegung 2 läuft</source>
        <translation>movement 2 running</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="185" />
        <source>wartet auf Rückmeldung</source>
        <translation>awaiting feedback</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="186" />
        <source>Lernschritt</source>
        <translation>learning step</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="187" />
        <source>Demonstration läuft</source>
        <translation>demonstration running</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="188" />
        <source>pausiert</source>
        <translation>paused</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="189" />
        <source>beendet</source>
        <translation>finished</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="195" />
        <source>noch kein Ergebnis</source>
        <translation>no result yet</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="196" />
        <source>daneben</source>
        <translation>missed</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="197" />
        <source>Simulation</source>
        <translation>simulation</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="197" />
        <source>von Hand</source>
        <translation>by hand</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="199" />
        <source>{verdict} ({source}, {d} m vom Loch)</source>
        <translation>{verdict} ({source}, {d} m from the hole)</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="201" />
        <source>{verdict} ({source})</source>
        <translation>{verdict} ({source})</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="215" />
        <source>Warte auf den Lehrknoten …</source>
        <translation>Waiting for the teach node …</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="239" />
        <source>Start</source>
        <translation>Start</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="224" />
        <source>(keine ID)</source>
        <translation>(no ID)</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="225" />
        <source>{g} (nur Präferenz)</source>
        <translation>{g} (preference only)</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="225" />
        <source>{g} (alle Meta-Modalitäten)</source>
        <translation>{g} (all meta-modalities)</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="227" />
        <source>simuliert (Minigolf-Modell bewertet)</source>
        <translation>simulated (minigolf model judges)</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="227" />
        <source>echter Arm (Treffer von Hand markieren)</source>
        <translation>real arm (mark hits by hand)</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="229" />
        <source>(unbekannt)</source>
        <translation>(unknown)</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="231" />
        <source>Durchgang {k} von {n}: {phase}</source>
        <translation>Trial {k} of {n}: {phase}</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="236" />
        <source>{done} von {n} Durchgängen abgeschlossen</source>
        <translation>{done} of {n} trials completed</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="237" />
        <source>Treffer bisher: {h}</source>
        <translation>Hits so far: {h}</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="239" />
        <source>Fortsetzen</source>
        <translation>Resume</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="240" />
        <source>Sitzung starten oder fortsetzen (Strg+S)</source>
        <translation>Start or resume the session (Ctrl+S)</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="249" />
        <source>Letzter Fehler: {e}</source>
        <translation>Last error: {e}</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="263" />
        <source>{call}: keine Antwort: {error}</source>
        <translation>{call}: no answer: {error}</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="265" />
        <source>{call}: unerwartete Antwort {r}</source>
        <translation>{call}: unexpected answer {r}</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="267" />
        <source>{call} abgelehnt: {reason}</source>
        <translation>{call} refused: {reason}</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="284" />
        <source>Sitzung wirklich beenden? Die restlichen Durchgänge entfallen.</source>
        <translation>Really end the session? The remaining trials will be skipped.</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="288" />
        <source>NOT-HALT ausgelöst</source>
        <translation>EMERGENCY STOP triggered</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="173" />
        <source>Bewegung {n} hat nicht eingelocht (Alt+{n})</source>
        <translation>Movement {n} missed the hole (Alt+{n})</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="169" />
        <source>Bewegung {n}:</source>
        <translation>Movement {n}:</translation>
    </message>
</context>
<context>
    <name>MovementPanel</name>
    <message>
        <location filename="../movement_panel.py" line="100" />
        <source>{play} wird gezeigt</source>
        <translation>{play} now showing</translation>
    </message>
    <message>
        <location filename="../movement_panel.py" line="130" />
        <source>{heart} Gefällt mir</source>
        <translation>{heart} I like it</translation>
    </message>
    <message>
        <location filename="../movement_panel.py" line="135" />
        <source>Bewegung {n}</source>
        <translation>Movement {n}</translation>
    </message>
    <message>
        <location filename="../movement_panel.py" line="136" />
        <source>{play} Wiederholen</source>
        <translation>{play} Replay</translation>
    </message>
    <message>
        <location filename="../movement_panel.py" line="137" />
        <source>Bewegung {n} noch einmal zeigen (Strg+{n})</source>
        <translation>Show movement {n} again (Ctrl+{n})</translation>
    </message>
    <message>
        <location filename="../movement_panel.py" line="138" />
        <source>Bewegung {n} gefällt mir (Taste {n})</source>
        <translation>I like movement {n} (key {n})</translation>
    </message>
    <message>
        <location filename="../movement_panel.py" line="139" />
        <source>Bewegung {n} gefällt mir</source>
        <translation>I like movement {n}</translation>
    </message>
    <message>
        <location filename="../movement_panel.py" line="142" />
        <source>Führung: so weitermachen</source>
        <translation>Guidance: more like this</translation>
    </message>
    <message>
        <location filename="../movement_panel.py" line="144" />
        <source>Korrektur: so nicht</source>
        <translation>Correction: not like this</translation>
    </message>
    <message>
        <location filename="../movement_panel.py" line="146" />
        <source>Als Fallback speichern</source>
        <translation>Save as fallback</translation>
    </message>
    <message>
        <location filename="../movement_panel.py" line="142" />
        <source>Diese Bewegung soll stark bevorzugt werden (nur mit ♥)</source>
        <translation>Strongly favour this movement (only with ♥)</translation>
    </message>
    <message>
        <location filename="../movement_panel.py" line="144" />
        <source>Diese Bewegung soll stark vermieden werden (nur ohne ♥)</source>
        <translation>Strongly avoid this movement (only without ♥)</translation>
    </message>
    <message>
        <location filename="../movement_panel.py" line="146" />
        <source>Diese Bewegung merken, um später zu ihr zurückzukehren (nur mit ♥)</source>
        <translation>Keep this movement to return to it later (only with ♥)</translation>
    </message>
</context>
<context>
    <name>ParticipantWindow</name>
    <message>
        <location filename="../participant.py" line="161" />
        <source>Roboter-Minigolf: Bewertung der Bewegungen</source>
        <translation>Robot minigolf: rate the movements</translation>
    </message>
    <message>
        <location filename="../participant.py" line="162" />
        <source>Absenden</source>
        <translation>Submit</translation>
    </message>
    <message>
        <location filename="../participant.py" line="163" />
        <source>Rückmeldung abschicken (Strg+Eingabe)</source>
        <translation>Send your feedback (Ctrl+Enter)</translation>
    </message>
    <message>
        <location filename="../participant.py" line="165" />
        <source>Fallback laden</source>
        <translation>Load fallback</translation>
    </message>
    <message>
        <location filename="../participant.py" line="166" />
        <source>Zur gespeicherten Fallback-Bewegung zurückkehren (Strg+L)</source>
        <translation>Return to the saved fallback movement (Ctrl+L)</translation>
    </message>
    <message>
        <location filename="../participant.py" line="171" />
        <source>Verbinde mit dem Roboter …</source>
        <translation>Connecting to the robot …</translation>
    </message>
    <message>
        <location filename="../participant.py" line="174" />
        <source>Bitte warten: die Sitzung hat noch nicht begonnen.</source>
        <translation>Please wait: the session has not started yet.</translation>
    </message>
    <message>
        <location filename="../participant.py" line="176" />
        <source>Der Roboter bereitet zwei neue Bewegungen vor …</source>
        <translation>The robot is preparing two new movements …</translation>
    </message>
    <message>
        <location filename="../participant.py" line="178" />
        <source>Bewegung 1 wird gezeigt. Bitte zuschauen.</source>
        <translation>Showing movement 1. Please watch.</translation>
    </message>
    <message>
        <location filename="../participant.py" line="180" />
        <source>Bewegung 2 wird gezeigt. Bitte zuschauen.</source>
        <translation>Showing movement 2. Please watch.</translation>
    </message>
    <message>
        <location filename="../participant.py" line="182" />
        <source>Welche Bewegung gefällt Ihnen? Wählen Sie und drücken Sie „Absenden“.</source>
        <translation>Which movement do you like? Choose, then press “Submit”.</translation>
    </message>
    <message>
        <location filename="../participant.py" line="184" />
        <source>Der Roboter lernt aus Ihrer Rückmeldung …</source>
        <translation>The robot is learning from your feedback …</translation>
    </message>
    <message>
        <location filename="../participant.py" line="186" />
        <source>Führen Sie den Arm mit der Hand. Danach „Demonstration beenden“ drücken.</source>
        <translation>Guide the arm by hand. Then press “End demonstration”.</translation>
    </message>
    <message>
        <location filename="../participant.py" line="188" />
        <source>Pause. Bitte warten.</source>
        <translation>Paused. Please wait.</translation>
    </message>
    <message>
        <location filename="../participant.py" line="189" />
        <source>Geschafft! Vielen Dank für Ihre Teilnahme.</source>
        <translation>Done! Thank you for taking part.</translation>
    </message>
    <message>
        <location filename="../participant.py" line="220" />
        <source>Noch kein Durchgang</source>
        <translation>No trial yet</translation>
    </message>
    <message>
        <location filename="../participant.py" line="222" />
        <source>Durchgang {k} von {n}</source>
        <translation>Trial {k} of {n}</translation>
    </message>
    <message>
        <location filename="../participant.py" line="246" />
        <source>Demonstration beenden</source>
        <translation>End demonstration</translation>
    </message>
    <message>
        <location filename="../participant.py" line="246" />
        <source>Demonstration starten</source>
        <translation>Start demonstration</translation>
    </message>
    <message>
        <location filename="../participant.py" line="248" />
        <source>Den Arm selbst führen und die Bewegung vormachen (Strg+D)</source>
        <translation>Guide the arm yourself and show the movement (Ctrl+D)</translation>
    </message>
    <message>
        <location filename="../participant.py" line="255" />
        <source>Geschwindigkeit angepasst: {note}</source>
        <translation>Speed adjusted: {note}</translation>
    </message>
    <message>
        <location filename="../participant.py" line="201" />
        <source>{a} × gewünscht, für {p} % der Bewegung an den Gelenkgrenzen langsamer (vor allem Gelenk {j}), im Mittel {e} ×</source>
        <translation>{a} × asked, slower at the joint limits for {p} % of the movement (mostly joint {j}), {e} × on average</translation>
    </message>
    <message>
        <location filename="../participant.py" line="205" />
        <source>{a} × gewünscht, wegen Gelenk {j} auf {b} × begrenzt</source>
        <translation>{a} × asked, limited to {b} × by joint {j}</translation>
    </message>
    <message>
        <location filename="../participant.py" line="208" />
        <source>{a} × gewünscht, wegen der Gelenkgrenzen auf {b} × begrenzt</source>
        <translation>{a} × asked, limited to {b} × by the joint limits</translation>
    </message>
    <message>
        <location filename="../participant.py" line="210" />
        <source>Bewegung {k}: {text}</source>
        <translation>Movement {k}: {text}</translation>
    </message>
    <message>
        <location filename="../participant.py" line="259" />
        <source>Diese Oberfläche ist für Gruppe {a}, die Sitzung läuft aber mit Gruppe {b}. Bitte die Versuchsleitung rufen.</source>
        <translation>This screen is for group {a}, but the session runs with group {b}. Please call the experimenter.</translation>
    </message>
    <message>
        <location filename="../participant.py" line="282" />
        <source>Keine Antwort vom Lehrsystem ({call}): {error}</source>
        <translation>No answer from the teaching system ({call}): {error}</translation>
    </message>
    <message>
        <location filename="../participant.py" line="285" />
        <source>Unerwartete Antwort vom Lehrsystem ({call}): {result}</source>
        <translation>Unexpected answer from the teaching system ({call}): {result}</translation>
    </message>
    <message>
        <location filename="../participant.py" line="289" />
        <source>Nicht möglich: {reason}</source>
        <translation>Not possible: {reason}</translation>
    </message>
    <message>
        <location filename="../participant.py" line="289" />
        <source>(kein Grund angegeben)</source>
        <translation>(no reason given)</translation>
    </message>
</context>
</TS>
