<?xml version="1.0" encoding="UTF-8"?>
<!-- SUMO's default passenger vType with its IDM, each vehicle at its lane's
     speed (speedDev 0: no random speed factor); cfcert sumo import reads it
     (docs/sumo.md). -->
<routes>
  <vType id="idm" carFollowModel="IDM" speedDev="0"/>
</routes>
