<?xml version='1.0' encoding='utf-8'?>
<!DOCTYPE TS>
<TS version="2.1" language="en_GB" sourcelanguage="de_DE">
<context>
    <name>CentralPanel</name>
    <message>
        <location filename="../central_panel.py" line="158" />
        <source>sehr wenig</source>
        <translation>very little</translation>
    </message>
    <message>
        <location filename="../central_panel.py" line="158" />
        <source>wenig</source>
        <translation>little</translation>
    </message>
    <message>
        <location filename="../central_panel.py" line="158" />
        <source>mittel</source>
        <translation>medium</translation>
    </message>
    <message>
        <location filename="../central_panel.py" line="158" />
        <source>viel</source>
        <translation>much</translation>
    </message>
    <message>
        <location filename="../central_panel.py" line="159" />
        <source>sehr viel</source>
        <translation>very much</translation>
    </message>
    <message>
        <location filename="../central_panel.py" line="165" />
        <source>{name} (Stufe {k} von {n})</source>
        <translation>{name} (level {k} of {n})</translation>
    </message>
    <message>
        <location filename="../central_panel.py" line="178" />
        <source>Erkundung</source>
        <translation>Exploration</translation>
    </message>
    <message>
        <location filename="../central_panel.py" line="177" />
        <source>Wie stark die nächsten Bewegungen variieren (Pfeiltasten)</source>
        <translation>How much the next movements vary (arrow keys)</translation>
    </message>
    <message>
        <location filename="../central_panel.py" line="181" />
        <source>Geschwindigkeit</source>
        <translation>Speed</translation>
    </message>
    <message>
        <location filename="../central_panel.py" line="180" />
        <source>Wie schnell der Arm die Bewegungen ausführt (Pfeiltasten)</source>
        <translation>How fast the arm executes the movements (arrow keys)</translation>
    </message>
    <message>
        <location filename="../central_panel.py" line="169" />
        <source>{factor} × Normaltempo</source>
        <translation>{factor} × normal speed</translation>
    </message>
    <message>
        <location filename="../central_panel.py" line="115" />
        <source>tatsächlich etwa {factor} ×</source>
        <translation>actually about {factor} ×</translation>
    </message>
</context>
<context>
    <name>EndPage</name>
    <message>
        <location filename="../pages.py" line="98" />
        <source>Geschafft! Vielen Dank für Ihre Teilnahme.</source>
        <translation>Done! Thank you for taking part.</translation>
    </message>
    <message>
        <location filename="../pages.py" line="99" />
        <source>Der Versuch ist zu Ende. Bitte wenden Sie sich an die Versuchsleitung.</source>
        <translation>The session is over. Please turn to the experimenter.</translation>
    </message>
</context>
<context>
    <name>ExperimenterPanel</name>
    <message>
        <location filename="../experimenter.py" line="212" />
        <source>Versuchsleitung: Roboter-Minigolf</source>
        <translation>Experimenter: robot minigolf</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="213" />
        <source>Sitzung</source>
        <translation>Session</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="214" />
        <source>Teilnehmer-ID:</source>
        <translation>Participant ID:</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="215" />
        <source>Gruppe:</source>
        <translation>Group:</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="216" />
        <source>Arm:</source>
        <translation>Arm:</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="217" />
        <source>Journal:</source>
        <translation>Journal:</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="218" />
        <source>Fortschritt</source>
        <translation>Progress</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="219" />
        <source>Pause</source>
        <translation>Pause</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="220" />
        <source>Laufende Bewegung abbrechen und pausieren (Strg+P)</source>
        <translation>Cancel the running movement and pause (Ctrl+P)</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="221" />
        <source>Sitzung beenden</source>
        <translation>End session</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="222" />
        <source>Sitzung vorzeitig beenden; das Journal bleibt erhalten (Strg+Q)</source>
        <translation>End the session early; the journal is kept (Ctrl+Q)</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="237" />
        <source>Treffer</source>
        <translation>Hit</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="226" />
        <source>Bewegung {n} hat eingelocht (Strg+{n})</source>
        <translation>Movement {n} holed the ball (Ctrl+{n})</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="227" />
        <source>Daneben</source>
        <translation>Missed</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="230" />
        <source>NOT-HALT (Esc)</source>
        <translation>EMERGENCY STOP (Esc)</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="231" />
        <source>Arm sofort anhalten und Sitzung pausieren</source>
        <translation>Stop the arm at once and pause the session</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="236" />
        <source>noch kein Ergebnis</source>
        <translation>no result yet</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="237" />
        <source>daneben</source>
        <translation>missed</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="238" />
        <source>Simulation</source>
        <translation>simulation</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="238" />
        <source>von Hand</source>
        <translation>by hand</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="240" />
        <source>{verdict} ({source}, {d} m vom Loch)</source>
        <translation>{verdict} ({source}, {d} m from the hole)</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="242" />
        <source>{verdict} ({source})</source>
        <translation>{verdict} ({source})</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="279" />
        <source>Warte auf den Lehrknoten …</source>
        <translation>Waiting for the teach node …</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="310" />
        <source>Start</source>
        <translation>Start</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="293" />
        <source>(keine ID)</source>
        <translation>(no ID)</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="294" />
        <source>{g} (nur Präferenz)</source>
        <translation>{g} (preference only)</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="294" />
        <source>{g} (alle Meta-Modalitäten)</source>
        <translation>{g} (all meta-modalities)</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="296" />
        <source>simuliert (Minigolf-Modell bewertet)</source>
        <translation>simulated (minigolf model judges)</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="296" />
        <source>echter Arm (Treffer von Hand markieren)</source>
        <translation>real arm (mark hits by hand)</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="298" />
        <source>(unbekannt)</source>
        <translation>(unknown)</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="300" />
        <source>Durchgang {k} von {n}: {phase}</source>
        <translation>Trial {k} of {n}: {phase}</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="307" />
        <source>{done} von {n} Durchgängen abgeschlossen</source>
        <translation>{done} of {n} trials completed</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="308" />
        <source>Treffer bisher: {h}</source>
        <translation>Hits so far: {h}</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="310" />
        <source>Fortsetzen</source>
        <translation>Resume</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="311" />
        <source>Sitzung starten oder fortsetzen (Strg+S)</source>
        <translation>Start or resume the session (Ctrl+S)</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="336" />
        <source>Letzter Fehler: {e}</source>
        <translation>Last error: {e}</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="364" />
        <source>{call} abgelehnt: {reason}</source>
        <translation>{call} refused: {reason}</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="387" />
        <source>Sitzung wirklich beenden? Die restlichen Durchgänge entfallen.</source>
        <translation>Really end the session? The remaining trials will be skipped.</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="391" />
        <source>NOT-HALT ausgelöst</source>
        <translation>EMERGENCY STOP triggered</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="228" />
        <source>Bewegung {n} hat nicht eingelocht (Alt+{n})</source>
        <translation>Movement {n} missed the hole (Alt+{n})</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="224" />
        <source>Bewegung {n}:</source>
        <translation>Movement {n}:</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="236" />
        <source>noch nicht gezeigt</source>
        <translation>not shown yet</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="250" />
        <source>Geschwindigkeit angepasst (Einzelheiten im Protokoll)</source>
        <translation>Speed adjusted (details in the log)</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="254" />
        <source>{a} × gewünscht, für {p} % der Bewegung an den Gelenkgrenzen langsamer (vor allem Gelenk {j}), im Mittel {e} ×</source>
        <translation>{a} × asked, slower at the joint limits for {p} % of the movement (mostly joint {j}), {e} × on average</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="258" />
        <source>{a} × gewünscht, wegen Gelenk {j} auf {b} × begrenzt</source>
        <translation>{a} × asked, limited to {b} × by joint {j}</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="261" />
        <source>{a} × gewünscht, wegen der Gelenkgrenzen auf {b} × begrenzt</source>
        <translation>{a} × asked, limited to {b} × by the joint limits</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="263" />
        <source>Bewegung {k}: {text}</source>
        <translation>Movement {k}: {text}</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="265" />
        <source>Geschwindigkeit angepasst: {note}</source>
        <translation>Speed adjusted: {note}</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="317" />
        <source>Treffer markieren</source>
        <translation>Mark hits</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="317" />
        <source>Treffer markieren: Durchgang {k}</source>
        <translation>Mark hits: trial {k}</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="325" />
        <source>„Absenden“ wartet auf die Markierung von Bewegung {m}.</source>
        <translation>“Submit” waits for the mark of movement {m}.</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="325" />
        <source> und </source>
        <translation> and </translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="357" />
        <source>{call}: keine Antwort vom Lehrknoten</source>
        <translation>{call}: no answer from the teach node</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="360" />
        <source>{call}: unerwartete Antwort</source>
        <translation>{call}: unexpected answer</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="367" />
        <source>{call}: {message}</source>
        <translation>{call}: {message}</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="397" />
        <source>Ja, beenden</source>
        <translation>Yes, end it</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="398" />
        <source>Nein, weiter</source>
        <translation>No, go on</translation>
    </message>
</context>
<context>
    <name>InstructionPage</name>
    <message>
        <location filename="../pages.py" line="46" />
        <source>So geht es</source>
        <translation>How it works</translation>
    </message>
    <message>
        <location filename="../pages.py" line="48" />
        <source>Der Roboter zeigt Ihnen in jedem Durchgang zwei Schläge: Bewegung 1 und Bewegung 2.</source>
        <translation>In every trial the robot shows you two putts: movement 1 and movement 2.</translation>
    </message>
    <message>
        <location filename="../pages.py" line="49" />
        <source>Mit {heart} „Gefällt mir“ sagen Sie, welche Bewegung Ihnen gefällt: keine, eine oder beide. Alles ist erlaubt.</source>
        <translation>With {heart} “I like it” you say which movement you like: none, one or both. Each is fine.</translation>
    </message>
    <message>
        <location filename="../pages.py" line="51" />
        <source>„Wiederholen“ zeigt eine Bewegung noch einmal.</source>
        <translation>“Replay” shows a movement once more.</translation>
    </message>
    <message>
        <location filename="../pages.py" line="55" />
        <source>„Führung: so weitermachen“ heißt: diese Bewegung stark bevorzugen (nur mit {heart}).</source>
        <translation>“Guidance: keep going” means: strongly prefer this movement (only with {heart}).</translation>
    </message>
    <message>
        <location filename="../pages.py" line="57" />
        <source>„Korrektur: so nicht“ heißt: diese Bewegung stark vermeiden (nur ohne {heart}).</source>
        <translation>“Correction: not like this” means: strongly avoid this movement (only without {heart}).</translation>
    </message>
    <message>
        <location filename="../pages.py" line="59" />
        <source>„Als Fallback speichern“ merkt sich eine Bewegung; „Fallback laden“ kehrt später zu ihr zurück.</source>
        <translation>“Save as fallback” keeps a movement; “Load fallback” returns to it later.</translation>
    </message>
    <message>
        <location filename="../pages.py" line="61" />
        <source>Der Regler „Erkundung“ bestimmt, wie verschieden die nächsten Bewegungen sind; „Geschwindigkeit“, wie schnell der Arm sie ausführt.</source>
        <translation>The “Exploration” slider sets how different the next movements are; “Speed” how fast the arm performs them.</translation>
    </message>
    <message>
        <location filename="../pages.py" line="63" />
        <source>Mit „Demonstration starten“ führen Sie den Arm selbst und machen die Bewegung vor.</source>
        <translation>With “Start demonstration” you guide the arm yourself and show the movement.</translation>
    </message>
    <message>
        <location filename="../pages.py" line="65" />
        <source>„Absenden“ schickt Ihre Auswahl. Dann lernt der Roboter daraus und zeigt zwei neue Bewegungen. Es gibt {n} Durchgänge.</source>
        <translation>“Submit” sends your choice. The robot then learns from it and shows two new movements. There are {n} trials.</translation>
    </message>
    <message>
        <location filename="../pages.py" line="67" />
        <source>Die Versuchsleitung startet gleich.</source>
        <translation>The experimenter will start in a moment.</translation>
    </message>
</context>
<context>
    <name>Messages</name>
    <message>
        <location filename="../texts.py" line="64" />
        <source>Absenden</source>
        <translation>Submit</translation>
    </message>
    <message>
        <location filename="../texts.py" line="49" />
        <source>Führung</source>
        <translation>Guidance</translation>
    </message>
    <message>
        <location filename="../texts.py" line="50" />
        <source>Korrektur</source>
        <translation>Correction</translation>
    </message>
    <message>
        <location filename="../texts.py" line="51" />
        <source>Als Fallback speichern</source>
        <translation>Save as fallback</translation>
    </message>
    <message>
        <location filename="../texts.py" line="52" />
        <source>Wiederholen</source>
        <translation>Replay</translation>
    </message>
    <message>
        <location filename="../texts.py" line="53" />
        <source>Erkundung</source>
        <translation>Exploration</translation>
    </message>
    <message>
        <location filename="../texts.py" line="54" />
        <source>Geschwindigkeit</source>
        <translation>Speed</translation>
    </message>
    <message>
        <location filename="../texts.py" line="55" />
        <source>Demonstration starten</source>
        <translation>Start demonstration</translation>
    </message>
    <message>
        <location filename="../texts.py" line="56" />
        <source>Demonstration beenden</source>
        <translation>End demonstration</translation>
    </message>
    <message>
        <location filename="../texts.py" line="57" />
        <source>Fallback laden</source>
        <translation>Load fallback</translation>
    </message>
    <message>
        <location filename="../texts.py" line="58" />
        <source>Treffer markieren</source>
        <translation>Mark hits</translation>
    </message>
    <message>
        <location filename="../texts.py" line="59" />
        <source>Start</source>
        <translation>Start</translation>
    </message>
    <message>
        <location filename="../texts.py" line="60" />
        <source>Pause</source>
        <translation>Pause</translation>
    </message>
    <message>
        <location filename="../texts.py" line="61" />
        <source>Sitzung beenden</source>
        <translation>End session</translation>
    </message>
    <message>
        <location filename="../texts.py" line="62" />
        <source>NOT-HALT</source>
        <translation>EMERGENCY STOP</translation>
    </message>
    <message>
        <location filename="../texts.py" line="63" />
        <source>Klick protokollieren</source>
        <translation>Record click</translation>
    </message>
    <message>
        <location filename="../texts.py" line="72" />
        <source>nicht gestartet</source>
        <translation>not started</translation>
    </message>
    <message>
        <location filename="../texts.py" line="73" />
        <source>neues Paar wird erzeugt</source>
        <translation>drawing a new pair</translation>
    </message>
    <message>
        <location filename="../texts.py" line="74" />
        <source>Bewegung 1 läuft</source>
        <translation>movement 1 running</translation>
    </message>
    <message>
        <location filename="../texts.py" line="75" />
        <source>Bewegung 2 läuft</source>
        <translation>movement 2 running</translation>
    </message>
    <message>
        <location filename="../texts.py" line="76" />
        <source>wartet auf Rückmeldung</source>
        <translation>awaiting feedback</translation>
    </message>
    <message>
        <location filename="../texts.py" line="77" />
        <source>Lernschritt</source>
        <translation>learning step</translation>
    </message>
    <message>
        <location filename="../texts.py" line="78" />
        <source>Demonstration läuft</source>
        <translation>demonstration running</translation>
    </message>
    <message>
        <location filename="../texts.py" line="79" />
        <source>pausiert</source>
        <translation>paused</translation>
    </message>
    <message>
        <location filename="../texts.py" line="80" />
        <source>beendet</source>
        <translation>finished</translation>
    </message>
    <message>
        <location filename="../texts.py" line="87" />
        <source>Treffer</source>
        <translation>hit</translation>
    </message>
    <message>
        <location filename="../texts.py" line="87" />
        <source>daneben</source>
        <translation>missed</translation>
    </message>
    <message>
        <location filename="../texts.py" line="88" />
        <source>nicht markiert</source>
        <translation>unmarked</translation>
    </message>
    <message>
        <location filename="../texts.py" line="93" />
        <source> und </source>
        <translation> and </translation>
    </message>
    <message>
        <location filename="../texts.py" line="98" />
        <source>„{control}“ ist jetzt nicht möglich (Phase: {phase})</source>
        <translation>“{control}” is not possible now (phase: {phase})</translation>
    </message>
    <message>
        <location filename="../texts.py" line="99" />
        <source>„{control}“ gibt es in Gruppe 1 nicht (nur Präferenz)</source>
        <translation>“{control}” does not exist in group 1 (preference only)</translation>
    </message>
    <message>
        <location filename="../texts.py" line="100" />
        <source>Es ist noch keine Fallback-Bewegung gespeichert</source>
        <translation>No fallback movement has been saved yet</translation>
    </message>
    <message>
        <location filename="../texts.py" line="101" />
        <source>Der Arm hat sich noch nicht zurückgemeldet ({reason}); Fortsetzen ist möglich, sobald er es tut, spätestens nach {seconds} s</source>
        <translation>The arm has not reported back yet ({reason}); resuming is possible once it has, at the latest after {seconds} s</translation>
    </message>
    <message>
        <location filename="../texts.py" line="103" />
        <source>Wartet auf die Treffer-Markierung der Versuchsleitung (Durchgang {trial}, Bewegung {movements})</source>
        <translation>Waiting for the experimenter’s hit marks (trial {trial}, movement {movements})</translation>
    </message>
    <message>
        <location filename="../texts.py" line="105" />
        <source>Sitzung gestartet</source>
        <translation>Session started</translation>
    </message>
    <message>
        <location filename="../texts.py" line="106" />
        <source>Sitzung fortgesetzt</source>
        <translation>Session resumed</translation>
    </message>
    <message>
        <location filename="../texts.py" line="107" />
        <source>Sitzung pausiert</source>
        <translation>Session paused</translation>
    </message>
    <message>
        <location filename="../texts.py" line="108" />
        <source>Sitzung beendet</source>
        <translation>Session ended</translation>
    </message>
    <message>
        <location filename="../texts.py" line="109" />
        <source>Arm angehalten</source>
        <translation>Arm stopped</translation>
    </message>
    <message>
        <location filename="../texts.py" line="111" />
        <source>Aus dem Journal wiederhergestellt bei Durchgang {trial}; zum Weitermachen „Start“ drücken</source>
        <translation>Restored from the journal at trial {trial}; press “Start” to go on</translation>
    </message>
    <message>
        <location filename="../texts.py" line="113" />
        <source>Der Arm ist wieder bereit; „Start“ zeigt die Bewegung noch einmal</source>
        <translation>The arm is ready again; “Start” shows the movement once more</translation>
    </message>
    <message>
        <location filename="../texts.py" line="114" />
        <source>Der Arm hat sich nicht innerhalb von {seconds} s zurückgemeldet ({reason}); bitte prüfen, dann „Start“ drücken</source>
        <translation>The arm did not report back within {seconds} s ({reason}); please check it, then press “Start”</translation>
    </message>
    <message>
        <location filename="../texts.py" line="117" />
        <source>Bewegung {movement} wurde nicht zu Ende ausgeführt ({reason})</source>
        <translation>Movement {movement} was not completed ({reason})</translation>
    </message>
    <message>
        <location filename="../texts.py" line="119" />
        <source>Interner Fehler ({reason})</source>
        <translation>Internal error ({reason})</translation>
    </message>
    <message>
        <location filename="../texts.py" line="120" />
        <source>Es ließ sich kein sicheres Bewegungspaar erzeugen ({reason})</source>
        <translation>No safe movement pair could be drawn ({reason})</translation>
    </message>
    <message>
        <location filename="../texts.py" line="121" />
        <source>Das Journal konnte nicht geschrieben werden ({reason})</source>
        <translation>The journal could not be written ({reason})</translation>
    </message>
    <message>
        <location filename="../texts.py" line="122" />
        <source>Nicht gespeichert, nichts geändert: das Journal ließ sich nicht schreiben ({reason}). Bitte Speicherplatz freigeben und erneut versuchen.</source>
        <translation>Not recorded, nothing changed: the journal could not be written ({reason}). Free space for the journal, then try again.</translation>
    </message>
    <message>
        <location filename="../texts.py" line="122" />
        <source>Rückmeldung angenommen</source>
        <translation>Feedback accepted</translation>
    </message>
    <message>
        <location filename="../texts.py" line="123" />
        <source>Rückmeldung angenommen; Sitzung beendet</source>
        <translation>Feedback accepted; session finished</translation>
    </message>
    <message>
        <location filename="../texts.py" line="124" />
        <source>Rückmeldung abgelehnt ({reason})</source>
        <translation>Feedback refused ({reason})</translation>
    </message>
    <message>
        <location filename="../texts.py" line="125" />
        <source>Bewegung {movement} wird wiederholt</source>
        <translation>Replaying movement {movement}</translation>
    </message>
    <message>
        <location filename="../texts.py" line="126" />
        <source>Erkundung auf Stufe {level}</source>
        <translation>Exploration at level {level}</translation>
    </message>
    <message>
        <location filename="../texts.py" line="127" />
        <source>Erkundung abgelehnt ({reason})</source>
        <translation>Exploration refused ({reason})</translation>
    </message>
    <message>
        <location filename="../texts.py" line="128" />
        <source>Geschwindigkeit {speed} ×</source>
        <translation>Speed {speed} ×</translation>
    </message>
    <message>
        <location filename="../texts.py" line="129" />
        <source>Geschwindigkeit {speed} × gewünscht, tatsächlich {effective} ×</source>
        <translation>Speed {speed} × asked, {effective} × in effect</translation>
    </message>
    <message>
        <location filename="../texts.py" line="131" />
        <source>Geschwindigkeit abgelehnt ({reason})</source>
        <translation>Speed refused ({reason})</translation>
    </message>
    <message>
        <location filename="../texts.py" line="132" />
        <source>Demonstration läuft: Arm führen, dann „Demonstration beenden“</source>
        <translation>Demonstration running: guide the arm, then “End demonstration”</translation>
    </message>
    <message>
        <location filename="../texts.py" line="134" />
        <source>Der Arm hat die Demonstration abgelehnt ({reason})</source>
        <translation>The arm refused the demonstration ({reason})</translation>
    </message>
    <message>
        <location filename="../texts.py" line="135" />
        <source>Die Demonstration ging verloren ({reason})</source>
        <translation>The demonstration was lost ({reason})</translation>
    </message>
    <message>
        <location filename="../texts.py" line="136" />
        <source>Demonstration beendet, aber nicht übernommen ({reason})</source>
        <translation>Demonstration ended but not used ({reason})</translation>
    </message>
    <message>
        <location filename="../texts.py" line="137" />
        <source>Demonstration von {seconds} s übernommen; neue Bewegungen folgen</source>
        <translation>Demonstration of {seconds} s taken; new movements follow</translation>
    </message>
    <message>
        <location filename="../texts.py" line="139" />
        <source>Fallback abgelehnt ({reason})</source>
        <translation>Fallback refused ({reason})</translation>
    </message>
    <message>
        <location filename="../texts.py" line="140" />
        <source>Fallback geladen; neue Bewegungen folgen</source>
        <translation>Fallback loaded; new movements follow</translation>
    </message>
    <message>
        <location filename="../texts.py" line="143" />
        <source>protokolliert</source>
        <translation>recorded</translation>
    </message>
    <message>
        <location filename="../texts.py" line="144" />
        <source>In der Phase „{phase}“ wird kein Klick protokolliert</source>
        <translation>No click is recorded in the phase “{phase}”</translation>
    </message>
    <message>
        <location filename="../texts.py" line="145" />
        <source>Durchgang {trial}, Bewegung {movement}: {verdict} markiert</source>
        <translation>Trial {trial}, movement {movement}: marked {verdict}</translation>
    </message>
    <message>
        <location filename="../texts.py" line="146" />
        <source>Durchgang {trial}, Bewegung {movement}: korrigiert auf {verdict} (vorher {previous})</source>
        <translation>Trial {trial}, movement {movement}: corrected to {verdict} (was {previous})</translation>
    </message>
    <message>
        <location filename="../texts.py" line="148" />
        <source>Bewegung {movement} von Durchgang {trial} ist noch nicht gelaufen</source>
        <translation>Movement {movement} of trial {trial} has not run yet</translation>
    </message>
    <message>
        <location filename="../texts.py" line="149" />
        <source>Bewegung {movement} von Durchgang {trial} läuft noch</source>
        <translation>Movement {movement} of trial {trial} is still running</translation>
    </message>
    <message>
        <location filename="../texts.py" line="150" />
        <source>Durchgang {trial} hat noch nicht begonnen (die Sitzung ist bei Durchgang {current})</source>
        <translation>Trial {trial} has not started yet (the session is at trial {current})</translation>
    </message>
    <message>
        <location filename="../texts.py" line="152" />
        <source>Der Durchgang muss eine ganze Zahl von 1 bis {n} sein</source>
        <translation>The trial must be a whole number from 1 to {n}</translation>
    </message>
    <message>
        <location filename="../texts.py" line="153" />
        <source>Treffer muss ja oder nein sein</source>
        <translation>Hit must be yes or no</translation>
    </message>
    <message>
        <location filename="../texts.py" line="154" />
        <source>Durchgang {trial}, Bewegung {movement} ist schon als {verdict} markiert</source>
        <translation>Trial {trial}, movement {movement} is already marked {verdict}</translation>
    </message>
    <message>
        <location filename="../texts.py" line="156" />
        <source>Die Bewegung muss 1 oder 2 sein</source>
        <translation>The movement must be 1 or 2</translation>
    </message>
    <message>
        <location filename="../texts.py" line="157" />
        <source>Geschwindigkeit {speed} liegt außerhalb von {lo} bis {hi}</source>
        <translation>Speed {speed} is outside {lo} to {hi}</translation>
    </message>
    <message>
        <location filename="../texts.py" line="158" />
        <source>Führung bei Bewegung {movement} passt nicht zur Auswahl der Herzen</source>
        <translation>Guidance on movement {movement} does not fit the hearts chosen</translation>
    </message>
    <message>
        <location filename="../texts.py" line="160" />
        <source>Korrektur bei Bewegung {movement} passt nicht zur Auswahl der Herzen</source>
        <translation>Correction on movement {movement} does not fit the hearts chosen</translation>
    </message>
    <message>
        <location filename="../texts.py" line="163" />
        <source>Fallback bei Bewegung {movement} braucht ein Herz</source>
        <translation>A fallback of movement {movement} needs a heart</translation>
    </message>
    <message>
        <location filename="../texts.py" line="164" />
        <source>Es ist noch kein Fallback gespeichert</source>
        <translation>No fallback has been saved yet</translation>
    </message>
    <message>
        <location filename="../texts.py" line="165" />
        <source>Die Aufzeichnung ist zu kurz ({got} von mindestens {need} Messpunkten)</source>
        <translation>The recording is too short ({got} of at least {need} samples)</translation>
    </message>
    <message>
        <location filename="../texts.py" line="167" />
        <source>Die Aufzeichnung enthält ungültige Werte</source>
        <translation>The recording holds invalid values</translation>
    </message>
    <message>
        <location filename="../texts.py" line="168" />
        <source>Die Zeitstempel der Aufzeichnung sind nicht aufsteigend</source>
        <translation>The recording’s time stamps do not increase</translation>
    </message>
    <message>
        <location filename="../texts.py" line="169" />
        <source>Die vorgeführte Bewegung ist nicht sicher nachzufahren</source>
        <translation>The demonstrated movement is not safe to replay</translation>
    </message>
    <message>
        <location filename="../texts.py" line="170" />
        <source>Dieser Arm kann keine Demonstration aufzeichnen</source>
        <translation>This arm cannot record a demonstration</translation>
    </message>
    <message>
        <location filename="../texts.py" line="171" />
        <source>Es läuft keine Demonstration</source>
        <translation>No demonstration is running</translation>
    </message>
    <message>
        <location filename="../texts.py" line="172" />
        <source>Der Lehrknoten ist nicht erreichbar ({service})</source>
        <translation>The teach node cannot be reached ({service})</translation>
    </message>
    <message>
        <location filename="../texts.py" line="173" />
        <source>Der Aufruf {service} ist fehlgeschlagen</source>
        <translation>The call {service} failed</translation>
    </message>
    <message>
        <location filename="../texts.py" line="193" />
        <source>Einzelheiten im Protokoll</source>
        <translation>details in the log</translation>
    </message>
    <message>
        <location filename="../texts.py" line="228" />
        <source>Meldung des Lehrsystems (Einzelheiten im Protokoll)</source>
        <translation>Message from the teaching system (details in the log)</translation>
    </message>
    <message>
        <location filename="../texts.py" line="141" />
        <source>„{command}“ galt einem früheren Bewegungspaar; jetzt wird Durchgang {trial} gezeigt</source>
        <translation>“{command}” was meant for an earlier pair of movements; trial {trial} is shown now</translation>
    </message>
    <message>
        <location filename="../texts.py" line="110" />
        <source>Arm angehalten, Sitzung pausiert</source>
        <translation>Arm stopped, session paused</translation>
    </message>
</context>
<context>
    <name>MovementPanel</name>
    <message>
        <location filename="../movement_panel.py" line="106" />
        <source>{play} wird gezeigt</source>
        <translation>{play} now showing</translation>
    </message>
    <message>
        <location filename="../movement_panel.py" line="136" />
        <source>{heart} Gefällt mir</source>
        <translation>{heart} I like it</translation>
    </message>
    <message>
        <location filename="../movement_panel.py" line="141" />
        <source>Bewegung {n}</source>
        <translation>Movement {n}</translation>
    </message>
    <message>
        <location filename="../movement_panel.py" line="142" />
        <source>{play} Wiederholen</source>
        <translation>{play} Replay</translation>
    </message>
    <message>
        <location filename="../movement_panel.py" line="143" />
        <source>Bewegung {n} noch einmal zeigen (Strg+{n})</source>
        <translation>Show movement {n} again (Ctrl+{n})</translation>
    </message>
    <message>
        <location filename="../movement_panel.py" line="144" />
        <source>Bewegung {n} gefällt mir (Taste {n})</source>
        <translation>I like movement {n} (key {n})</translation>
    </message>
    <message>
        <location filename="../movement_panel.py" line="145" />
        <source>Bewegung {n} gefällt mir</source>
        <translation>I like movement {n}</translation>
    </message>
    <message>
        <location filename="../movement_panel.py" line="148" />
        <source>Führung: so weitermachen</source>
        <translation>Guidance: more like this</translation>
    </message>
    <message>
        <location filename="../movement_panel.py" line="150" />
        <source>Korrektur: so nicht</source>
        <translation>Correction: not like this</translation>
    </message>
    <message>
        <location filename="../movement_panel.py" line="152" />
        <source>Als Fallback speichern</source>
        <translation>Save as fallback</translation>
    </message>
    <message>
        <location filename="../movement_panel.py" line="148" />
        <source>Diese Bewegung soll stark bevorzugt werden (nur mit ♥)</source>
        <translation>Strongly favour this movement (only with ♥)</translation>
    </message>
    <message>
        <location filename="../movement_panel.py" line="150" />
        <source>Diese Bewegung soll stark vermieden werden (nur ohne ♥)</source>
        <translation>Strongly avoid this movement (only without ♥)</translation>
    </message>
    <message>
        <location filename="../movement_panel.py" line="152" />
        <source>Diese Bewegung merken, um später zu ihr zurückzukehren (nur mit ♥)</source>
        <translation>Keep this movement to return to it later (only with ♥)</translation>
    </message>
    <message>
        <location filename="../movement_panel.py" line="159" />
        <source>Führung und Fallback erst nach ♥, Korrektur nur ohne ♥.</source>
        <translation>Guidance and fallback need ♥ first, correction only without ♥.</translation>
    </message>
</context>
<context>
    <name>Notices</name>
    <message>
        <location filename="../notices.py" line="27" />
        <source>Verbinde mit dem Roboter …</source>
        <translation>Connecting to the robot …</translation>
    </message>
    <message>
        <location filename="../notices.py" line="30" />
        <source>Bitte warten: die Sitzung hat noch nicht begonnen.</source>
        <translation>Please wait: the session has not started yet.</translation>
    </message>
    <message>
        <location filename="../notices.py" line="32" />
        <source>Der Roboter bereitet zwei neue Bewegungen vor …</source>
        <translation>The robot is preparing two new movements …</translation>
    </message>
    <message>
        <location filename="../notices.py" line="34" />
        <source>Bewegung 1 wird gezeigt. Bitte zuschauen.</source>
        <translation>Showing movement 1. Please watch.</translation>
    </message>
    <message>
        <location filename="../notices.py" line="36" />
        <source>Bewegung 2 wird gezeigt. Bitte zuschauen.</source>
        <translation>Showing movement 2. Please watch.</translation>
    </message>
    <message>
        <location filename="../notices.py" line="38" />
        <source>Keine, eine oder beide Bewegungen mit ♥ markieren, dann „Absenden“.</source>
        <translation>Mark none, one or both movements with ♥, then “Submit”.</translation>
    </message>
    <message>
        <location filename="../notices.py" line="40" />
        <source>Der Roboter lernt aus Ihrer Rückmeldung …</source>
        <translation>The robot is learning from your feedback …</translation>
    </message>
    <message>
        <location filename="../notices.py" line="42" />
        <source>Führen Sie den Arm mit der Hand. Danach „Demonstration beenden“ drücken.</source>
        <translation>Guide the arm by hand. Then press “End demonstration”.</translation>
    </message>
    <message>
        <location filename="../notices.py" line="44" />
        <source>Pause. Bitte warten.</source>
        <translation>Paused. Please wait.</translation>
    </message>
    <message>
        <location filename="../notices.py" line="45" />
        <source>Die Sitzung ist zu Ende.</source>
        <translation>The session is over.</translation>
    </message>
    <message>
        <location filename="../notices.py" line="54" />
        <source>Der Roboter fährt langsamer als gewünscht: schneller geht es bei diesen Bewegungen nicht.</source>
        <translation>The robot moves slower than asked: these movements cannot go faster.</translation>
    </message>
    <message>
        <location filename="../notices.py" line="56" />
        <source>Der Roboter fährt an manchen Stellen langsamer als gewünscht.</source>
        <translation>The robot moves slower than asked in places.</translation>
    </message>
    <message>
        <location filename="../notices.py" line="69" />
        <source>Einen Moment bitte: die Versuchsleitung trägt noch ein, ob der Ball eingelocht wurde. Danach können Sie absenden.</source>
        <translation>One moment please: the experimenter is noting whether the ball went in. Then you can submit.</translation>
    </message>
    <message>
        <location filename="../notices.py" line="79" />
        <source>Der Roboter wird gerade geprüft. Es geht gleich weiter.</source>
        <translation>The robot is being checked. It will go on in a moment.</translation>
    </message>
    <message>
        <location filename="../notices.py" line="80" />
        <source>Kurze Pause: die Versuchsleitung macht gleich weiter.</source>
        <translation>A short pause: the experimenter will go on in a moment.</translation>
    </message>
    <message>
        <location filename="../notices.py" line="84" />
        <source>Ihre Vorführung wurde nicht übernommen. Sie können es noch einmal versuchen oder die beiden Bewegungen bewerten.</source>
        <translation>Your demonstration was not used. You can try again or rate the two movements.</translation>
    </message>
</context>
<context>
    <name>ParticipantWindow</name>
    <message>
        <location filename="../participant.py" line="233" />
        <source>Roboter-Minigolf: Bewertung der Bewegungen</source>
        <translation>Robot minigolf: rate the movements</translation>
    </message>
    <message>
        <location filename="../participant.py" line="234" />
        <source>Absenden</source>
        <translation>Submit</translation>
    </message>
    <message>
        <location filename="../participant.py" line="235" />
        <source>Rückmeldung abschicken (Strg+Eingabe)</source>
        <translation>Send your feedback (Ctrl+Enter)</translation>
    </message>
    <message>
        <location filename="../participant.py" line="237" />
        <source>Fallback laden</source>
        <translation>Load fallback</translation>
    </message>
    <message>
        <location filename="../participant.py" line="238" />
        <source>Zur gespeicherten Fallback-Bewegung zurückkehren (Strg+L)</source>
        <translation>Return to the saved fallback movement (Ctrl+L)</translation>
    </message>
    <message>
        <location filename="../participant.py" line="277" />
        <source>Noch kein Durchgang</source>
        <translation>No trial yet</translation>
    </message>
    <message>
        <location filename="../participant.py" line="279" />
        <source>Durchgang {k} von {n}</source>
        <translation>Trial {k} of {n}</translation>
    </message>
    <message>
        <location filename="../participant.py" line="305" />
        <source>Demonstration beenden</source>
        <translation>End demonstration</translation>
    </message>
    <message>
        <location filename="../participant.py" line="305" />
        <source>Demonstration starten</source>
        <translation>Start demonstration</translation>
    </message>
    <message>
        <location filename="../participant.py" line="307" />
        <source>Den Arm selbst führen und die Bewegung vormachen (Strg+D)</source>
        <translation>Guide the arm yourself and show the movement (Ctrl+D)</translation>
    </message>
    <message>
        <location filename="../participant.py" line="323" />
        <source>Diese Oberfläche ist für Gruppe {a}, die Sitzung läuft aber mit Gruppe {b}. Bitte die Versuchsleitung rufen.</source>
        <translation>This screen is for group {a}, but the session runs with group {b}. Please call the experimenter.</translation>
    </message>
    <message>
        <location filename="../participant.py" line="356" />
        <source>Nicht möglich: {reason}</source>
        <translation>Not possible: {reason}</translation>
    </message>
    <message>
        <location filename="../participant.py" line="356" />
        <source>(kein Grund angegeben)</source>
        <translation>(no reason given)</translation>
    </message>
    <message>
        <location filename="../participant.py" line="347" />
        <source>Keine Antwort vom Lehrsystem. Bitte die Versuchsleitung rufen.</source>
        <translation>No answer from the teaching system. Please call the experimenter.</translation>
    </message>
    <message>
        <location filename="../participant.py" line="351" />
        <source>Unerwartete Antwort vom Lehrsystem. Bitte die Versuchsleitung rufen.</source>
        <translation>Unexpected answer from the teaching system. Please call the experimenter.</translation>
    </message>
</context>
<context>
    <name>PastMarks</name>
    <message>
        <location filename="../past_marks.py" line="50" />
        <source>Frühere Durchgänge (zum Korrigieren eine Zelle wählen)</source>
        <translation>Earlier trials (choose a cell to correct it)</translation>
    </message>
    <message>
        <location filename="../past_marks.py" line="51" />
        <source>Durchgang</source>
        <translation>Trial</translation>
    </message>
    <message>
        <location filename="../past_marks.py" line="51" />
        <source>Bewegung 1</source>
        <translation>Movement 1</translation>
    </message>
    <message>
        <location filename="../past_marks.py" line="51" />
        <source>Bewegung 2</source>
        <translation>Movement 2</translation>
    </message>
    <message>
        <location filename="../past_marks.py" line="52" />
        <source>Korrektur: Treffer</source>
        <translation>Correct to: hit</translation>
    </message>
    <message>
        <location filename="../past_marks.py" line="53" />
        <source>Korrektur: daneben</source>
        <translation>Correct to: missed</translation>
    </message>
    <message>
        <location filename="../past_marks.py" line="62" />
        <source>Treffer</source>
        <translation>Hit</translation>
    </message>
    <message>
        <location filename="../past_marks.py" line="62" />
        <source>Daneben</source>
        <translation>Missed</translation>
    </message>
    <message>
        <location filename="../past_marks.py" line="100" />
        <source>Durchgang {k}, Bewegung {m}</source>
        <translation>Trial {k}, movement {m}</translation>
    </message>
    <message>
        <location filename="../past_marks.py" line="100" />
        <source>Keine Zelle gewählt</source>
        <translation>No cell chosen</translation>
    </message>
</context>
<context>
    <name>StartDialog</name>
    <message>
        <location filename="../start_dialog.py" line="100" />
        <source>Roboter-Minigolf: neue Sitzung</source>
        <translation>Robot minigolf: new session</translation>
    </message>
    <message>
        <location filename="../start_dialog.py" line="101" />
        <source>Neue Sitzung</source>
        <translation>New session</translation>
    </message>
    <message>
        <location filename="../start_dialog.py" line="102" />
        <source>Teilnehmer-ID:</source>
        <translation>Participant ID:</translation>
    </message>
    <message>
        <location filename="../start_dialog.py" line="102" />
        <source>Gruppe:</source>
        <translation>Group:</translation>
    </message>
    <message>
        <location filename="../start_dialog.py" line="102" />
        <source>Sprache der Teilnehmenden:</source>
        <translation>Participant’s language:</translation>
    </message>
    <message>
        <location filename="../start_dialog.py" line="102" />
        <source>Arm:</source>
        <translation>Arm:</translation>
    </message>
    <message>
        <location filename="../start_dialog.py" line="102" />
        <source>Bildschirm Teilnehmende:</source>
        <translation>Participant’s screen:</translation>
    </message>
    <message>
        <location filename="../start_dialog.py" line="102" />
        <source>Bildschirm Versuchsleitung:</source>
        <translation>Experimenter’s screen:</translation>
    </message>
    <message>
        <location filename="../start_dialog.py" line="107" />
        <source>z. B. P07 (nur Buchstaben, Ziffern, - und _)</source>
        <translation>e.g. P07 (letters, digits, - and _ only)</translation>
    </message>
    <message>
        <location filename="../start_dialog.py" line="110" />
        <source>1: nur Präferenz</source>
        <translation>1: preference only</translation>
    </message>
    <message>
        <location filename="../start_dialog.py" line="110" />
        <source>2: alle Meta-Modalitäten</source>
        <translation>2: all meta-modalities</translation>
    </message>
    <message>
        <location filename="../start_dialog.py" line="110" />
        <source>Deutsch</source>
        <translation>German</translation>
    </message>
    <message>
        <location filename="../start_dialog.py" line="110" />
        <source>Englisch</source>
        <translation>English</translation>
    </message>
    <message>
        <location filename="../start_dialog.py" line="110" />
        <source>echter Arm (Treffer von Hand)</source>
        <translation>real arm (hits marked by hand)</translation>
    </message>
    <message>
        <location filename="../start_dialog.py" line="110" />
        <source>simuliert (Minigolf-Modell)</source>
        <translation>simulated (minigolf model)</translation>
    </message>
    <message>
        <location filename="../start_dialog.py" line="125" />
        <source>Teilnehmer-Fenster im Vollbild (Kiosk)</source>
        <translation>Participant window full screen (kiosk)</translation>
    </message>
    <message>
        <location filename="../start_dialog.py" line="126" />
        <source>Ja, diese Sitzung fortsetzen</source>
        <translation>Yes, resume this session</translation>
    </message>
    <message>
        <location filename="../start_dialog.py" line="127" />
        <source>Starten</source>
        <translation>Start</translation>
    </message>
    <message>
        <location filename="../start_dialog.py" line="128" />
        <source>Abbrechen</source>
        <translation>Cancel</translation>
    </message>
    <message>
        <location filename="../start_dialog.py" line="136" />
        <source>{k}: {name} ({w}×{h})</source>
        <translation>{k}: {name} ({w}×{h})</translation>
    </message>
    <message>
        <location filename="../start_dialog.py" line="138" />
        <source>1: Hauptbildschirm</source>
        <translation>1: primary screen</translation>
    </message>
    <message>
        <location filename="../start_dialog.py" line="161" />
        <source>Bitte eine Teilnehmer-ID eingeben.</source>
        <translation>Please enter a participant ID.</translation>
    </message>
    <message>
        <location filename="../start_dialog.py" line="163" />
        <source>Die ID darf nur Buchstaben (A–Z, ohne Umlaute), Ziffern, - und _ enthalten, muss mit einem Buchstaben oder einer Ziffer beginnen und höchstens {n} Zeichen lang sein.</source>
        <translation>The ID may hold only letters (A–Z, no accents), digits, - and _, must start with a letter or a digit and be at most {n} characters long.</translation>
    </message>
    <message>
        <location filename="../start_dialog.py" line="167" />
        <source>{pid} hat die Sitzung schon abgeschlossen. Bitte eine neue ID vergeben.</source>
        <translation>{pid} has already finished the session. Please give a new ID.</translation>
    </message>
    <message>
        <location filename="../start_dialog.py" line="169" />
        <source>{pid} gehört zu Gruppe {g}; die Gruppe lässt sich nicht wechseln.</source>
        <translation>{pid} belongs to group {g}; the group cannot be changed.</translation>
    </message>
    <message>
        <location filename="../start_dialog.py" line="172" />
        <source>Das Journal von {pid} ist nicht lesbar. Bitte prüfen (Einzelheiten im Tooltip).</source>
        <translation>The journal of {pid} cannot be read. Please check it (details in the tooltip).</translation>
    </message>
    <message>
        <location filename="../start_dialog.py" line="176" />
        <source>Für {pid} gibt es eine unterbrochene Sitzung (bis Durchgang {k}). Sie wird fortgesetzt, wenn Sie das bestätigen.</source>
        <translation>{pid} has an interrupted session (up to trial {k}). It is resumed once you confirm.</translation>
    </message>
    <message>
        <location filename="../start_dialog.py" line="179" />
        <source>Bitte bestätigen, dass die Sitzung fortgesetzt werden soll.</source>
        <translation>Please confirm that the session is to be resumed.</translation>
    </message>
</context>
</TS>