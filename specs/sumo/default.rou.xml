<?xml version="1.0" encoding="UTF-8"?>
<!-- SUMO's default passenger vTypes with its IDM and with its default
     model, Krauss, each vehicle at its lane's speed (speedDev 0: no random
     speed factor); cfcert sumo import reads them (docs/sumo.md). -->
<routes>
  <vType id="idm" carFollowModel="IDM" speedDev="0"/>
  <vType id="krauss" carFollowModel="Krauss" speedDev="0"/>
</routes>
