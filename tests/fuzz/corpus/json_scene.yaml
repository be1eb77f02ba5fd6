{"bodies": {"c": {"type": "spring_chain", "from": 0, "to": 1}}, "constraints": [{"type": "clamp", "body": "c", "at": {"y": 0}}]}
