<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE TS>
<TS version="2.1" language="en_GB" sourcelanguage="de_DE">
<context>
    <name>CentralPanel</name>
    <message>
        <location filename="../central_panel.py" line="158"/>
        <source>sehr wenig</source>
        <translation>very little</translation>
    </message>
    <message>
        <location filename="../central_panel.py" line="158"/>
        <source>wenig</source>
        <translation>little</translation>
    </message>
    <message>
        <location filename="../central_panel.py" line="158"/>
        <source>mittel</source>
        <translation>medium</translation>
    </message>
    <message>
        <location filename="../central_panel.py" line="158"/>
        <source>viel</source>
        <translation>much</translation>
    </message>
    <message>
        <location filename="../central_panel.py" line="159"/>
        <source>sehr viel</source>
        <translation>very much</translation>
    </message>
    <message>
        <location filename="../central_panel.py" line="165"/>
        <source>{name} (Stufe {k} von {n})</source>
        <translation>{name} (level {k} of {n})</translation>
    </message>
    <message>
        <location filename="../central_panel.py" line="178"/>
        <source>Erkundung</source>
        <translation>Exploration</translation>
    </message>
    <message>
        <location filename="../central_panel.py" line="177"/>
        <source>Wie stark die nächsten Bewegungen variieren (Pfeiltasten)</source>
        <translation>How much the next movements vary (arrow keys)</translation>
    </message>
    <message>
        <location filename="../central_panel.py" line="181"/>
        <source>Geschwindigkeit</source>
        <translation>Speed</translation>
    </message>
    <message>
        <location filename="../central_panel.py" line="180"/>
        <source>Wie schnell der Arm die Bewegungen ausführt (Pfeiltasten)</source>
        <translation>How fast the arm executes the movements (arrow keys)</translation>
    </message>
    <message>
        <location filename="../central_panel.py" line="169"/>
        <source>{factor} × Normaltempo</source>
        <translation>{factor} × normal speed</translation>
    </message>
    <message>
        <location filename="../central_panel.py" line="115"/>
        <source>tatsächlich etwa {factor} ×</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>EndPage</name>
    <message>
        <location filename="../pages.py" line="98"/>
        <source>Geschafft! Vielen Dank für Ihre Teilnahme.</source>
        <translation type="unfinished">Done! Thank you for taking part.</translation>
    </message>
    <message>
        <location filename="../pages.py" line="99"/>
        <source>Der Versuch ist zu Ende. Bitte wenden Sie sich an die Versuchsleitung.</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>ExperimenterPanel</name>
    <message>
        <location filename="../experimenter.py" line="230"/>
        <source>Versuchsleitung: Roboter-Minigolf</source>
        <translation>Experimenter: robot minigolf</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="231"/>
        <source>Sitzung</source>
        <translation>Session</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="232"/>
        <source>Teilnehmer-ID:</source>
        <translation>Participant ID:</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="233"/>
        <source>Gruppe:</source>
        <translation>Group:</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="234"/>
        <source>Arm:</source>
        <translation>Arm:</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="235"/>
        <source>Journal:</source>
        <translation>Journal:</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="236"/>
        <source>Fortschritt</source>
        <translation>Progress</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="237"/>
        <source>Pause</source>
        <translation>Pause</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="238"/>
        <source>Laufende Bewegung abbrechen und pausieren (Strg+P)</source>
        <translation>Cancel the running movement and pause (Ctrl+P)</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="239"/>
        <source>Sitzung beenden</source>
        <translation>End session</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="240"/>
        <source>Sitzung vorzeitig beenden; das Journal bleibt erhalten (Strg+Q)</source>
        <translation>End the session early; the journal is kept (Ctrl+Q)</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="267"/>
        <source>Treffer</source>
        <translation>Hit</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="244"/>
        <source>Bewegung {n} hat eingelocht (Strg+{n})</source>
        <translation>Movement {n} holed the ball (Ctrl+{n})</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="245"/>
        <source>Daneben</source>
        <translation>Missed</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="252"/>
        <source>NOT-HALT (Esc)</source>
        <translation>EMERGENCY STOP (Esc)</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="253"/>
        <source>Arm sofort anhalten und Sitzung pausieren</source>
        <translation>Stop the arm at once and pause the session</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="258"/>
        <source>noch kein Ergebnis</source>
        <translation>no result yet</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="267"/>
        <source>daneben</source>
        <translation>missed</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="260"/>
        <source>Simulation</source>
        <translation>simulation</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="260"/>
        <source>von Hand</source>
        <translation>by hand</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="262"/>
        <source>{verdict} ({source}, {d} m vom Loch)</source>
        <translation>{verdict} ({source}, {d} m from the hole)</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="264"/>
        <source>{verdict} ({source})</source>
        <translation>{verdict} ({source})</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="304"/>
        <source>Warte auf den Lehrknoten …</source>
        <translation>Waiting for the teach node …</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="335"/>
        <source>Start</source>
        <translation>Start</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="318"/>
        <source>(keine ID)</source>
        <translation>(no ID)</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="319"/>
        <source>{g} (nur Präferenz)</source>
        <translation>{g} (preference only)</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="319"/>
        <source>{g} (alle Meta-Modalitäten)</source>
        <translation>{g} (all meta-modalities)</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="321"/>
        <source>simuliert (Minigolf-Modell bewertet)</source>
        <translation>simulated (minigolf model judges)</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="321"/>
        <source>echter Arm (Treffer von Hand markieren)</source>
        <translation>real arm (mark hits by hand)</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="323"/>
        <source>(unbekannt)</source>
        <translation>(unknown)</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="325"/>
        <source>Durchgang {k} von {n}: {phase}</source>
        <translation>Trial {k} of {n}: {phase}</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="332"/>
        <source>{done} von {n} Durchgängen abgeschlossen</source>
        <translation>{done} of {n} trials completed</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="333"/>
        <source>Treffer bisher: {h}</source>
        <translation>Hits so far: {h}</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="335"/>
        <source>Fortsetzen</source>
        <translation>Resume</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="336"/>
        <source>Sitzung starten oder fortsetzen (Strg+S)</source>
        <translation>Start or resume the session (Ctrl+S)</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="361"/>
        <source>Letzter Fehler: {e}</source>
        <translation>Last error: {e}</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="423"/>
        <source>{call} abgelehnt: {reason}</source>
        <translation>{call} refused: {reason}</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="449"/>
        <source>Sitzung wirklich beenden? Die restlichen Durchgänge entfallen.</source>
        <translation>Really end the session? The remaining trials will be skipped.</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="453"/>
        <source>NOT-HALT ausgelöst</source>
        <translation>EMERGENCY STOP triggered</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="246"/>
        <source>Bewegung {n} hat nicht eingelocht (Alt+{n})</source>
        <translation>Movement {n} missed the hole (Alt+{n})</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="242"/>
        <source>Bewegung {n}:</source>
        <translation>Movement {n}:</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="248"/>
        <source>Frühere Durchgänge (zum Korrigieren eine Zelle wählen)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="249"/>
        <source>Durchgang</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="249"/>
        <source>Bewegung 1</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="249"/>
        <source>Bewegung 2</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="250"/>
        <source>Korrektur: Treffer</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="251"/>
        <source>Korrektur: daneben</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="258"/>
        <source>noch nicht gezeigt</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="275"/>
        <source>Geschwindigkeit angepasst (Einzelheiten im Protokoll)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="279"/>
        <source>{a} × gewünscht, für {p} % der Bewegung an den Gelenkgrenzen langsamer (vor allem Gelenk {j}), im Mittel {e} ×</source>
        <translation type="unfinished">{a} × asked, slower at the joint limits for {p} % of the movement (mostly joint {j}), {e} × on average</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="283"/>
        <source>{a} × gewünscht, wegen Gelenk {j} auf {b} × begrenzt</source>
        <translation type="unfinished">{a} × asked, limited to {b} × by joint {j}</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="286"/>
        <source>{a} × gewünscht, wegen der Gelenkgrenzen auf {b} × begrenzt</source>
        <translation type="unfinished">{a} × asked, limited to {b} × by the joint limits</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="288"/>
        <source>Bewegung {k}: {text}</source>
        <translation type="unfinished">Movement {k}: {text}</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="290"/>
        <source>Geschwindigkeit angepasst: {note}</source>
        <translation type="unfinished">Speed adjusted: {note}</translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="342"/>
        <source>Treffer markieren</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="342"/>
        <source>Treffer markieren: Durchgang {k}</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="350"/>
        <source>„Absenden“ wartet auf die Markierung von Bewegung {m}.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="350"/>
        <source> und </source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="396"/>
        <source>Durchgang {k}, Bewegung {m}</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="396"/>
        <source>Keine Zelle gewählt</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="416"/>
        <source>{call}: keine Antwort vom Lehrknoten</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="419"/>
        <source>{call}: unerwartete Antwort</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="426"/>
        <source>{call}: {message}</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="459"/>
        <source>Ja, beenden</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../experimenter.py" line="460"/>
        <source>Nein, weiter</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>InstructionPage</name>
    <message>
        <location filename="../pages.py" line="46"/>
        <source>So geht es</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../pages.py" line="48"/>
        <source>Der Roboter zeigt Ihnen in jedem Durchgang zwei Schläge: Bewegung 1 und Bewegung 2.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../pages.py" line="49"/>
        <source>Mit {heart} „Gefällt mir“ sagen Sie, welche Bewegung Ihnen gefällt: keine, eine oder beide. Alles ist erlaubt.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../pages.py" line="51"/>
        <source>„Wiederholen“ zeigt eine Bewegung noch einmal.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../pages.py" line="55"/>
        <source>„Führung: so weitermachen“ heißt: diese Bewegung stark bevorzugen (nur mit {heart}).</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../pages.py" line="57"/>
        <source>„Korrektur: so nicht“ heißt: diese Bewegung stark vermeiden (nur ohne {heart}).</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../pages.py" line="59"/>
        <source>„Als Fallback speichern“ merkt sich eine Bewegung; „Fallback laden“ kehrt später zu ihr zurück.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../pages.py" line="61"/>
        <source>Der Regler „Erkundung“ bestimmt, wie verschieden die nächsten Bewegungen sind; „Geschwindigkeit“, wie schnell der Arm sie ausführt.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../pages.py" line="63"/>
        <source>Mit „Demonstration starten“ führen Sie den Arm selbst und machen die Bewegung vor.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../pages.py" line="65"/>
        <source>„Absenden“ schickt Ihre Auswahl. Dann lernt der Roboter daraus und zeigt zwei neue Bewegungen. Es gibt {n} Durchgänge.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../pages.py" line="67"/>
        <source>Die Versuchsleitung startet gleich.</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Messages</name>
    <message>
        <location filename="../texts.py" line="64"/>
        <source>Absenden</source>
        <translation type="unfinished">Submit</translation>
    </message>
    <message>
        <location filename="../texts.py" line="49"/>
        <source>Führung</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="50"/>
        <source>Korrektur</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="51"/>
        <source>Als Fallback speichern</source>
        <translation type="unfinished">Save as fallback</translation>
    </message>
    <message>
        <location filename="../texts.py" line="52"/>
        <source>Wiederholen</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="53"/>
        <source>Erkundung</source>
        <translation type="unfinished">Exploration</translation>
    </message>
    <message>
        <location filename="../texts.py" line="54"/>
        <source>Geschwindigkeit</source>
        <translation type="unfinished">Speed</translation>
    </message>
    <message>
        <location filename="../texts.py" line="55"/>
        <source>Demonstration starten</source>
        <translation type="unfinished">Start demonstration</translation>
    </message>
    <message>
        <location filename="../texts.py" line="56"/>
        <source>Demonstration beenden</source>
        <translation type="unfinished">End demonstration</translation>
    </message>
    <message>
        <location filename="../texts.py" line="57"/>
        <source>Fallback laden</source>
        <translation type="unfinished">Load fallback</translation>
    </message>
    <message>
        <location filename="../texts.py" line="58"/>
        <source>Treffer markieren</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="59"/>
        <source>Start</source>
        <translation type="unfinished">Start</translation>
    </message>
    <message>
        <location filename="../texts.py" line="60"/>
        <source>Pause</source>
        <translation type="unfinished">Pause</translation>
    </message>
    <message>
        <location filename="../texts.py" line="61"/>
        <source>Sitzung beenden</source>
        <translation type="unfinished">End session</translation>
    </message>
    <message>
        <location filename="../texts.py" line="62"/>
        <source>NOT-HALT</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="63"/>
        <source>Klick protokollieren</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="72"/>
        <source>nicht gestartet</source>
        <translation type="unfinished">not started</translation>
    </message>
    <message>
        <location filename="../texts.py" line="73"/>
        <source>neues Paar wird erzeugt</source>
        <translation type="unfinished">creating a new pair</translation>
    </message>
    <message>
        <location filename="../texts.py" line="74"/>
        <source>Bewegung 1 läuft</source>
        <translation type="unfinished">movement 1 running</translation>
    </message>
    <message>
        <location filename="../texts.py" line="75"/>
        <source>Bewegung 2 läuft</source>
        <translation type="unfinished">movement 2 running</translation>
    </message>
    <message>
        <location filename="../texts.py" line="76"/>
        <source>wartet auf Rückmeldung</source>
        <translation type="unfinished">awaiting feedback</translation>
    </message>
    <message>
        <location filename="../texts.py" line="77"/>
        <source>Lernschritt</source>
        <translation type="unfinished">learning step</translation>
    </message>
    <message>
        <location filename="../texts.py" line="78"/>
        <source>Demonstration läuft</source>
        <translation type="unfinished">demonstration running</translation>
    </message>
    <message>
        <location filename="../texts.py" line="79"/>
        <source>pausiert</source>
        <translation type="unfinished">paused</translation>
    </message>
    <message>
        <location filename="../texts.py" line="80"/>
        <source>beendet</source>
        <translation type="unfinished">finished</translation>
    </message>
    <message>
        <location filename="../texts.py" line="87"/>
        <source>Treffer</source>
        <translation type="unfinished">Hit</translation>
    </message>
    <message>
        <location filename="../texts.py" line="87"/>
        <source>daneben</source>
        <translation type="unfinished">missed</translation>
    </message>
    <message>
        <location filename="../texts.py" line="88"/>
        <source>nicht markiert</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="93"/>
        <source> und </source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="98"/>
        <source>„{control}“ ist jetzt nicht möglich (Phase: {phase})</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="99"/>
        <source>„{control}“ gibt es in Gruppe 1 nicht (nur Präferenz)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="100"/>
        <source>Es ist noch keine Fallback-Bewegung gespeichert</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="101"/>
        <source>Der Arm hat sich noch nicht zurückgemeldet ({reason}); Fortsetzen ist möglich, sobald er es tut, spätestens nach {seconds} s</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="103"/>
        <source>Wartet auf die Treffer-Markierung der Versuchsleitung (Durchgang {trial}, Bewegung {movements})</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="105"/>
        <source>Sitzung gestartet</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="106"/>
        <source>Sitzung fortgesetzt</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="107"/>
        <source>Sitzung pausiert</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="108"/>
        <source>Sitzung beendet</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="109"/>
        <source>Arm angehalten</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="110"/>
        <source>NOT-HALT: Arm angehalten, Sitzung pausiert</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="111"/>
        <source>Aus dem Journal wiederhergestellt bei Durchgang {trial}; zum Weitermachen „Start“ drücken</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="113"/>
        <source>Der Arm ist wieder bereit; „Start“ zeigt die Bewegung noch einmal</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="114"/>
        <source>Der Arm hat sich nicht innerhalb von {seconds} s zurückgemeldet ({reason}); bitte prüfen, dann „Start“ drücken</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="116"/>
        <source>Bewegung {movement} wurde nicht zu Ende ausgeführt ({reason})</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="117"/>
        <source>Interner Fehler ({reason})</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="118"/>
        <source>Es ließ sich kein sicheres Bewegungspaar erzeugen ({reason})</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="119"/>
        <source>Das Journal konnte nicht geschrieben werden ({reason})</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="120"/>
        <source>Rückmeldung angenommen</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="121"/>
        <source>Rückmeldung angenommen; Sitzung beendet</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="122"/>
        <source>Rückmeldung abgelehnt ({reason})</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="123"/>
        <source>Bewegung {movement} wird wiederholt</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="124"/>
        <source>Erkundung auf Stufe {level}</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="125"/>
        <source>Erkundung abgelehnt ({reason})</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="126"/>
        <source>Geschwindigkeit {speed} ×</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="127"/>
        <source>Geschwindigkeit {speed} × gewünscht, tatsächlich {effective} ×</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="128"/>
        <source>Geschwindigkeit abgelehnt ({reason})</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="129"/>
        <source>Demonstration läuft: Arm führen, dann „Demonstration beenden“</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="130"/>
        <source>Der Arm hat die Demonstration abgelehnt ({reason})</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="131"/>
        <source>Die Demonstration ging verloren ({reason})</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="132"/>
        <source>Demonstration beendet, aber nicht übernommen ({reason})</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="133"/>
        <source>Demonstration von {seconds} s übernommen; neue Bewegungen folgen</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="134"/>
        <source>Fallback abgelehnt ({reason})</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="135"/>
        <source>Fallback geladen; neue Bewegungen folgen</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="136"/>
        <source>protokolliert</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="137"/>
        <source>In der Phase „{phase}“ wird kein Klick protokolliert</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="138"/>
        <source>Durchgang {trial}, Bewegung {movement}: {verdict} markiert</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="139"/>
        <source>Durchgang {trial}, Bewegung {movement}: korrigiert auf {verdict} (vorher {previous})</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="141"/>
        <source>Bewegung {movement} von Durchgang {trial} ist noch nicht gelaufen</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="142"/>
        <source>Bewegung {movement} von Durchgang {trial} läuft noch</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="143"/>
        <source>Durchgang {trial} hat noch nicht begonnen (die Sitzung ist bei Durchgang {current})</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="145"/>
        <source>Der Durchgang muss eine ganze Zahl von 1 bis {n} sein</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="146"/>
        <source>Treffer muss ja oder nein sein</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="147"/>
        <source>Durchgang {trial}, Bewegung {movement} ist schon als {verdict} markiert</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="148"/>
        <source>Die Bewegung muss 1 oder 2 sein</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="149"/>
        <source>Geschwindigkeit {speed} liegt außerhalb von {lo} bis {hi}</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="150"/>
        <source>Führung bei Bewegung {movement} passt nicht zur Auswahl der Herzen</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="151"/>
        <source>Korrektur bei Bewegung {movement} passt nicht zur Auswahl der Herzen</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="153"/>
        <source>Fallback bei Bewegung {movement} braucht ein Herz</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="154"/>
        <source>Es ist noch kein Fallback gespeichert</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="155"/>
        <source>Die Aufzeichnung ist zu kurz ({got} von mindestens {need} Messpunkten)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="157"/>
        <source>Die Aufzeichnung enthält ungültige Werte</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="158"/>
        <source>Die Zeitstempel der Aufzeichnung sind nicht aufsteigend</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="159"/>
        <source>Die vorgeführte Bewegung ist nicht sicher nachzufahren</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="160"/>
        <source>Dieser Arm kann keine Demonstration aufzeichnen</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="161"/>
        <source>Es läuft keine Demonstration</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="162"/>
        <source>Der Lehrknoten ist nicht erreichbar ({service})</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="163"/>
        <source>Der Aufruf {service} ist fehlgeschlagen</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="183"/>
        <source>Einzelheiten im Protokoll</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../texts.py" line="218"/>
        <source>Meldung des Lehrsystems (Einzelheiten im Protokoll)</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>MovementPanel</name>
    <message>
        <location filename="../movement_panel.py" line="106"/>
        <source>{play} wird gezeigt</source>
        <translation>{play} now showing</translation>
    </message>
    <message>
        <location filename="../movement_panel.py" line="136"/>
        <source>{heart} Gefällt mir</source>
        <translation>{heart} I like it</translation>
    </message>
    <message>
        <location filename="../movement_panel.py" line="141"/>
        <source>Bewegung {n}</source>
        <translation>Movement {n}</translation>
    </message>
    <message>
        <location filename="../movement_panel.py" line="142"/>
        <source>{play} Wiederholen</source>
        <translation>{play} Replay</translation>
    </message>
    <message>
        <location filename="../movement_panel.py" line="143"/>
        <source>Bewegung {n} noch einmal zeigen (Strg+{n})</source>
        <translation>Show movement {n} again (Ctrl+{n})</translation>
    </message>
    <message>
        <location filename="../movement_panel.py" line="144"/>
        <source>Bewegung {n} gefällt mir (Taste {n})</source>
        <translation>I like movement {n} (key {n})</translation>
    </message>
    <message>
        <location filename="../movement_panel.py" line="145"/>
        <source>Bewegung {n} gefällt mir</source>
        <translation>I like movement {n}</translation>
    </message>
    <message>
        <location filename="../movement_panel.py" line="148"/>
        <source>Führung: so weitermachen</source>
        <translation>Guidance: more like this</translation>
    </message>
    <message>
        <location filename="../movement_panel.py" line="150"/>
        <source>Korrektur: so nicht</source>
        <translation>Correction: not like this</translation>
    </message>
    <message>
        <location filename="../movement_panel.py" line="152"/>
        <source>Als Fallback speichern</source>
        <translation>Save as fallback</translation>
    </message>
    <message>
        <location filename="../movement_panel.py" line="148"/>
        <source>Diese Bewegung soll stark bevorzugt werden (nur mit ♥)</source>
        <translation>Strongly favour this movement (only with ♥)</translation>
    </message>
    <message>
        <location filename="../movement_panel.py" line="150"/>
        <source>Diese Bewegung soll stark vermieden werden (nur ohne ♥)</source>
        <translation>Strongly avoid this movement (only without ♥)</translation>
    </message>
    <message>
        <location filename="../movement_panel.py" line="152"/>
        <source>Diese Bewegung merken, um später zu ihr zurückzukehren (nur mit ♥)</source>
        <translation>Keep this movement to return to it later (only with ♥)</translation>
    </message>
    <message>
        <location filename="../movement_panel.py" line="159"/>
        <source>Führung und Fallback erst nach ♥, Korrektur nur ohne ♥.</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>ParticipantWindow</name>
    <message>
        <location filename="../participant.py" line="219"/>
        <source>Roboter-Minigolf: Bewertung der Bewegungen</source>
        <translation>Robot minigolf: rate the movements</translation>
    </message>
    <message>
        <location filename="../participant.py" line="220"/>
        <source>Absenden</source>
        <translation>Submit</translation>
    </message>
    <message>
        <location filename="../participant.py" line="221"/>
        <source>Rückmeldung abschicken (Strg+Eingabe)</source>
        <translation>Send your feedback (Ctrl+Enter)</translation>
    </message>
    <message>
        <location filename="../participant.py" line="223"/>
        <source>Fallback laden</source>
        <translation>Load fallback</translation>
    </message>
    <message>
        <location filename="../participant.py" line="224"/>
        <source>Zur gespeicherten Fallback-Bewegung zurückkehren (Strg+L)</source>
        <translation>Return to the saved fallback movement (Ctrl+L)</translation>
    </message>
    <message>
        <location filename="../participant.py" line="229"/>
        <source>Verbinde mit dem Roboter …</source>
        <translation>Connecting to the robot …</translation>
    </message>
    <message>
        <location filename="../participant.py" line="232"/>
        <source>Bitte warten: die Sitzung hat noch nicht begonnen.</source>
        <translation>Please wait: the session has not started yet.</translation>
    </message>
    <message>
        <location filename="../participant.py" line="234"/>
        <source>Der Roboter bereitet zwei neue Bewegungen vor …</source>
        <translation>The robot is preparing two new movements …</translation>
    </message>
    <message>
        <location filename="../participant.py" line="236"/>
        <source>Bewegung 1 wird gezeigt. Bitte zuschauen.</source>
        <translation>Showing movement 1. Please watch.</translation>
    </message>
    <message>
        <location filename="../participant.py" line="238"/>
        <source>Bewegung 2 wird gezeigt. Bitte zuschauen.</source>
        <translation>Showing movement 2. Please watch.</translation>
    </message>
    <message>
        <location filename="../participant.py" line="242"/>
        <source>Der Roboter lernt aus Ihrer Rückmeldung …</source>
        <translation>The robot is learning from your feedback …</translation>
    </message>
    <message>
        <location filename="../participant.py" line="244"/>
        <source>Führen Sie den Arm mit der Hand. Danach „Demonstration beenden“ drücken.</source>
        <translation>Guide the arm by hand. Then press “End demonstration”.</translation>
    </message>
    <message>
        <location filename="../participant.py" line="246"/>
        <source>Pause. Bitte warten.</source>
        <translation>Paused. Please wait.</translation>
    </message>
    <message>
        <location filename="../participant.py" line="247"/>
        <source>Geschafft! Vielen Dank für Ihre Teilnahme.</source>
        <translation>Done! Thank you for taking part.</translation>
    </message>
    <message>
        <location filename="../participant.py" line="308"/>
        <source>Noch kein Durchgang</source>
        <translation>No trial yet</translation>
    </message>
    <message>
        <location filename="../participant.py" line="310"/>
        <source>Durchgang {k} von {n}</source>
        <translation>Trial {k} of {n}</translation>
    </message>
    <message>
        <location filename="../participant.py" line="336"/>
        <source>Demonstration beenden</source>
        <translation>End demonstration</translation>
    </message>
    <message>
        <location filename="../participant.py" line="336"/>
        <source>Demonstration starten</source>
        <translation>Start demonstration</translation>
    </message>
    <message>
        <location filename="../participant.py" line="338"/>
        <source>Den Arm selbst führen und die Bewegung vormachen (Strg+D)</source>
        <translation>Guide the arm yourself and show the movement (Ctrl+D)</translation>
    </message>
    <message>
        <location filename="../participant.py" line="355"/>
        <source>Diese Oberfläche ist für Gruppe {a}, die Sitzung läuft aber mit Gruppe {b}. Bitte die Versuchsleitung rufen.</source>
        <translation>This screen is for group {a}, but the session runs with group {b}. Please call the experimenter.</translation>
    </message>
    <message>
        <location filename="../participant.py" line="388"/>
        <source>Nicht möglich: {reason}</source>
        <translation>Not possible: {reason}</translation>
    </message>
    <message>
        <location filename="../participant.py" line="388"/>
        <source>(kein Grund angegeben)</source>
        <translation>(no reason given)</translation>
    </message>
    <message>
        <location filename="../participant.py" line="240"/>
        <source>Keine, eine oder beide Bewegungen mit ♥ markieren, dann „Absenden“.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../participant.py" line="254"/>
        <source>Der Roboter fährt langsamer als gewünscht: schneller geht es bei diesen Bewegungen nicht.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../participant.py" line="255"/>
        <source>Der Roboter fährt an manchen Stellen langsamer als gewünscht.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../participant.py" line="262"/>
        <source>Der Roboter wird gerade geprüft. Es geht gleich weiter.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../participant.py" line="263"/>
        <source>Kurze Pause: die Versuchsleitung macht gleich weiter.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../participant.py" line="265"/>
        <source>Einen Moment bitte: die Versuchsleitung trägt noch ein, ob der Ball eingelocht wurde. Danach können Sie absenden.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../participant.py" line="268"/>
        <source>Ihre Vorführung wurde nicht übernommen. Sie können es noch einmal versuchen oder die beiden Bewegungen bewerten.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../participant.py" line="379"/>
        <source>Keine Antwort vom Lehrsystem. Bitte die Versuchsleitung rufen.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../participant.py" line="383"/>
        <source>Unerwartete Antwort vom Lehrsystem. Bitte die Versuchsleitung rufen.</source>
        <translation type="unfinished"></translation>
    </message>
</context>
</TS>
