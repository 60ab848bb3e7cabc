%YAML:1.0
---
m:
   rows: 1
   :x
