task:
  k_pos_x: 600
---
&a ,
